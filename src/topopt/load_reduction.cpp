#include "topopt/load_reduction.h"

#include <Eigen/Dense>
#include <algorithm>

#include "core/error.h"

namespace fab::topopt {

LoadReduction reduce_load_cases(const SparseLoads& loads, double rel_tol) {
    const int m = static_cast<int>(loads.dofs.size()), T = static_cast<int>(loads.cases.size());
    LoadReduction out;
    out.original_cases = T;
    out.reduced.dofs = loads.dofs;
    Eigen::MatrixXd F(m, T);
    for (int t = 0; t < T; ++t) {
        if (static_cast<int>(loads.cases[t].size()) != m)
            throw InputError("",
                             "load case " + std::to_string(t) + " has the wrong number of forces");
        for (int k = 0; k < m; ++k) F(k, t) = loads.cases[t][k];
    }
    if (m == 0 || T == 0) return out;
    const Eigen::MatrixXd M = F * F.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    const Eigen::VectorXd& lambda = eig.eigenvalues();  // increasing
    const double top = std::max(lambda(m - 1), 0.0), trace = std::max(M.trace(), 1e-300);
    double dropped = 0;
    for (int k = m - 1; k >= 0; --k) {
        if (lambda(k) <= rel_tol * top || lambda(k) <= 0) {
            dropped += std::max(lambda(k), 0.0);
            continue;
        }
        const double s = std::sqrt(lambda(k));
        std::vector<double> g(m);
        for (int i = 0; i < m; ++i) g[i] = s * eig.eigenvectors()(i, k);
        out.reduced.cases.push_back(std::move(g));
    }
    out.dropped_fraction = dropped / trace;
    return out;
}

std::vector<std::vector<double>> dense_loads(const SparseLoads& loads, int dofs) {
    std::vector<std::vector<double>> out;
    for (const std::vector<double>& c : loads.cases) {
        std::vector<double> f(dofs, 0.0);
        for (size_t k = 0; k < loads.dofs.size(); ++k) f.at(loads.dofs[k]) += c[k];
        out.push_back(std::move(f));
    }
    return out;
}

}  // namespace fab::topopt
