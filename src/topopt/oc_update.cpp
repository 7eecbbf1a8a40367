#include "topopt/oc_update.h"

#include <algorithm>
#include <cmath>

namespace fab::topopt {

namespace {

// x_e(mu) = clamp(xb_e * mu, lo_e, hi_e) with mu = 1 / sqrt(lambda); xb_e = +inf (a sensitivity
// that overflowed) wants material at any mu > 0, xb_e = 0 none.
struct Candidate {
    const std::vector<double>& x;
    const std::vector<double>& xb;
    const std::vector<double>& fixed;
    const VolumeMap& volume;
    double move;

    double lo(size_t e) const { return std::max(0.0, x[e] - move); }
    double hi(size_t e) const { return std::min(1.0, x[e] + move); }
    bool is_fixed(size_t e) const { return !fixed.empty() && fixed[e] >= 0; }
    double value(size_t e, double mu) const {
        if (is_fixed(e)) return fixed[e];
        if (xb[e] == 0 || mu == 0) return lo(e);
        if (std::isinf(xb[e]) || std::isinf(mu)) return hi(e);
        return std::max(lo(e), std::min(hi(e), xb[e] * mu));
    }
    double fill(double mu, std::vector<double>& x_new) const {
        double sum = volume.offset;
        for (size_t e = 0; e < x.size(); ++e) sum += volume.weights[e] * (x_new[e] = value(e, mu));
        return sum;
    }
};

// top88's bisection on lambda in [l1, l2] (kept so results match the published code), at most
// `steps` halvings. Returns false when it did not reach the tolerance within them.
bool top88_bisection(const Candidate& c, double target_sum, const OcParams& params, int steps,
                     std::vector<double>& x_new) {
    double l1 = params.l1, l2 = params.l2;
    for (int k = 0; k < steps; ++k) {
        if (!((l2 - l1) / (l1 + l2) > params.bisection_tol)) return true;
        const double lmid = 0.5 * (l2 + l1);
        if (c.fill(1.0 / std::sqrt(lmid), x_new) > target_sum)
            l1 = lmid;
        else
            l2 = lmid;
    }
    return false;
}

// The exact multiplier: sum(mu) is piecewise linear and non-decreasing in mu, with breakpoints
// where an element leaves its lower bound (lo / xb) or reaches its upper one (hi / xb). Sweeping
// them in order finds the segment where the sum crosses the target; no iteration, any scale.
double exact_mu(const Candidate& c, double target_sum) {
    struct Break {
        double mu, slope, constant;  // crossing it adds slope * mu and constant to the sum
    };
    std::vector<Break> breaks;
    double constant = c.volume.offset, slope = 0;
    for (size_t e = 0; e < c.x.size(); ++e) {
        const double w = c.volume.weights[e];
        if (c.is_fixed(e)) {
            constant += w * c.fixed[e];
            continue;
        }
        const double lo = c.lo(e), hi = c.hi(e), xb = c.xb[e];
        if (xb == 0 || std::isinf(xb)) {  // constant for every mu in (0, inf)
            constant += w * (xb == 0 ? lo : hi);
            continue;
        }
        constant += w * lo;
        breaks.push_back({lo / xb, w * xb, -w * lo});
        breaks.push_back({hi / xb, -w * xb, w * hi});
    }
    std::sort(breaks.begin(), breaks.end(),
              [](const Break& a, const Break& b) { return a.mu < b.mu; });
    for (const Break& b : breaks) {
        // Before this breakpoint the sum is constant + slope * mu.
        const double at_break = constant + slope * b.mu;
        if (at_break >= target_sum) return slope > 0 ? (target_sum - constant) / slope : b.mu;
        constant += b.constant;
        slope += b.slope;
    }
    return INFINITY;  // even every element at its upper bound stays below the target
}

}  // namespace

double oc_update(const std::vector<double>& x, const std::vector<double>& dc,
                 const std::vector<double>& dv, const VolumeMap& volume, double target_sum,
                 const std::vector<double>& fixed, std::vector<double>& x_new,
                 const OcParams& params) {
    const size_t n = x.size();
    x_new.resize(n);
    // B_e = -dc / dv does not depend on lambda: x sqrt(B / lambda) = x sqrt(B) / sqrt(lambda).
    // A NaN sensitivity (0 / 0) carries no information: no growth.
    std::vector<double> xb(n);
    for (size_t e = 0; e < n; ++e) {
        const double b = -dc[e] / dv[e];
        xb[e] = b > 0 ? x[e] * std::sqrt(b) : 0.0;
        if (std::isnan(xb[e])) xb[e] = 0;
    }
    const Candidate c{x, xb, fixed, volume, params.move};
    // Most problems: the target lies between the sums at lambda = l2 and lambda -> l1, and
    // top88's bisection reaches its tolerance in a few dozen halvings. Sensitivities at a scale
    // the fixed bracket cannot resolve (tiny or huge loads), or a target that no multiplier
    // reaches within the move limit, take the exact multiplier instead.
    const bool bracketed = params.l1 == 0 &&
                           c.fill(1.0 / std::sqrt(params.l2), x_new) <= target_sum &&
                           c.fill(INFINITY, x_new) > target_sum;
    if (!bracketed || !top88_bisection(c, target_sum, params, params.max_bisections, x_new))
        c.fill(exact_mu(c, target_sum), x_new);
    double change = 0;
    for (size_t e = 0; e < n; ++e) change = std::max(change, std::abs(x_new[e] - x[e]));
    return change;
}

}  // namespace fab::topopt
