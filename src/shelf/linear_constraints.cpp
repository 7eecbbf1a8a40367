// Dense least-norm solve with Eigen's CompleteOrthogonalDecomposition, which returns the
// minimum-norm least-squares solution of rank-deficient systems. Only the variables that appear
// in a row take part (the others cannot move: their component of X is zero).
#include "shelf/linear_constraints.h"

#include <Eigen/Dense>
#include <cmath>
#include <unordered_map>

namespace fab::shelf {

LeastNormResult solve_least_norm(const std::vector<LinearConstraint>& rows, const std::vector<double>& u0,
                                 double tolerance) {
    LeastNormResult r;
    r.u = u0;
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
