// The least-norm edit of thesis 3.2.2: minimise ||U(S) - U(S0)|| subject to M(C) U(S) = K(C)
// plus the user's edits, solved as X = U - U0 with M X = K - M U0 by a rank-revealing
// decomposition (redundant constraints are expected: the system is rank deficient).
#pragma once
#include <vector>

#include "shelf/plank.h"

namespace fab::shelf {

struct LeastNormResult {
    std::vector<double> u;    // U(S)
    double residual = 0;      // ||M U - K||
    bool consistent = false;  // the rows have a common solution (residual ~ 0)
    int rank = 0;
};

// Rows are full constraints sum(coef * U[var]) = rhs (synthesis, dynamic and edit rows alike).
LeastNormResult solve_least_norm(const std::vector<LinearConstraint>& rows,
                                 const std::vector<double>& u0, double tolerance = 1e-7);

}  // namespace fab::shelf
