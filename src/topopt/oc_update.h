// Optimality-criteria update of top88 (lines 54-62): x_new = clamp(x sqrt(-dc / dv / lambda))
// within a move limit, the volume multiplier lambda found by bisection on [l1, l2] until
// (l2 - l1) / (l1 + l2) <= 1e-3. The bisection is bounded: when [l1, l2] does not bracket the
// multiplier or max_bisections halvings do not reach the tolerance (sensitivities at scales such
// as 1e-185 or 1e+200, non-finite ones, unreachable targets), the multiplier is solved exactly
// from the piecewise-linear volume (one sort), so every call ends after O(n log n) work.
#pragma once
#include <cstdint>
#include <vector>

namespace fab::topopt {

struct OcParams {
    double move = 0.2;
    double l1 = 0.0, l2 = 1e9;
    double bisection_tol = 1e-3;
    int max_bisections = 100;  // from l2 = 1e9 down to a multiplier of ~1e-21
};

// The physical volume is linear in the design variables: sum(xPhys) = weights . x_new + offset
// (weights = 1 without density filter; H' (1 ./ Hs) with it), so each bisection step costs one
// dot product instead of a filter pass (the same sum as top88's sum(xPhys(:)) up to rounding).
struct VolumeMap {
    std::vector<double> weights;
    double offset = 0;
};

// Elements with fixed[e] >= 0 take that value (passive void 0 / solid 1). Writes x_new and
// returns max |x_new - x| (top88's "change").
double oc_update(const std::vector<double>& x, const std::vector<double>& dc,
                 const std::vector<double>& dv, const VolumeMap& volume, double target_sum,
                 const std::vector<double>& fixed, std::vector<double>& x_new,
                 const OcParams& params = {});

}  // namespace fab::topopt
