// Dense least-norm solve with Eigen's CompleteOrthogonalDecomposition, which returns the
// minimum-norm least-squares solution of rank-deficient systems. Only the variables that appear
// in a row take part (the others cannot move: their component of X is zero).
#include "shelf/linear_constraints.h"

#include <Eigen/Dense>
#include <cmath>
#include <unordered_map>

namespace fab::shelf {

namespace {

// Rows whose right-hand side is already met (residual 0 at U0) and that share no variable, even
// through other rows, with a row that is not met keep X = 0 on their variables in the least-norm
// solution: the system is block diagonal. Only the blocks that must move are factorised.
std::vector<size_t> active_rows(const std::vector<LinearConstraint>& rows,
                                const std::vector<double>& u0, double tolerance) {
    std::unordered_map<int, int> parent;
    auto find = [&](int v) {
        parent.emplace(v, v);
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const LinearConstraint& c : rows)
        for (size_t t = 1; t < c.terms.size(); ++t)
            parent[find(c.terms[t].first)] = find(c.terms[0].first);
    std::unordered_map<int, bool> moving;
    for (const LinearConstraint& c : rows) {
        double res = c.rhs;
        for (auto [v, k] : c.terms) res -= k * u0[size_t(v)];
        if (std::abs(res) > tolerance && !c.terms.empty()) moving[find(c.terms[0].first)] = true;
        if (std::abs(res) > tolerance && c.terms.empty()) moving[-1] = true;
    }
    std::vector<size_t> out;
    for (size_t i = 0; i < rows.size(); ++i)
        if (rows[i].terms.empty() ? moving.count(-1) : moving.count(find(rows[i].terms[0].first)))
            out.push_back(i);
    return out;
}

}  // namespace

LeastNormResult solve_least_norm(const std::vector<LinearConstraint>& all_rows,
                                 const std::vector<double>& u0, double tolerance) {
    LeastNormResult r;
    r.u = u0;
    std::vector<LinearConstraint> rows;
    for (size_t i : active_rows(all_rows, u0, tolerance * 1e-3)) rows.push_back(all_rows[i]);
    std::unordered_map<int, int> column;
    std::vector<int> vars;
    for (const LinearConstraint& c : rows)
        for (auto [v, k] : c.terms)
            if (k != 0 && column.emplace(v, int(vars.size())).second) vars.push_back(v);
    if (rows.empty() || vars.empty()) {
        r.consistent = true;
        for (const LinearConstraint& c : rows)
            if (std::abs(c.rhs) > tolerance) r.consistent = false;
        return r;
    }
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), Eigen::Index(vars.size()));
    Eigen::VectorXd rhs(Eigen::Index(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) {
        double res = rows[i].rhs;
        for (auto [v, k] : rows[i].terms) {
            if (k == 0) continue;
            m(Eigen::Index(i), column[v]) += k;
            res -= k * u0[size_t(v)];
        }
        rhs(Eigen::Index(i)) = res;
    }
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(m.rows(), m.cols());
    cod.setThreshold(1e-10);
    cod.compute(m);
    Eigen::VectorXd x = cod.solve(rhs);
    r.rank = int(cod.rank());
    r.residual = (m * x - rhs).norm();
    r.consistent = r.residual <= tolerance * std::max(1.0, rhs.norm());
    for (size_t j = 0; j < vars.size(); ++j) r.u[size_t(vars[j])] += x(Eigen::Index(j));
    return r;
}

}  // namespace fab::shelf
