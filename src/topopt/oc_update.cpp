#include "topopt/oc_update.h"

#include <algorithm>
#include <cmath>

namespace fab::topopt {

double oc_update(const std::vector<double>& x, const std::vector<double>& dc,
                 const std::vector<double>& dv, const VolumeMap& volume, double target_sum,
                 const std::vector<double>& fixed, std::vector<double>& x_new,
                 const OcParams& params) {
    const size_t n = x.size();
    x_new.resize(n);
    // B_e = -dc / dv does not depend on lambda: x sqrt(B / lambda) = x sqrt(B) / sqrt(lambda).
    std::vector<double> xb(n);
    for (size_t e = 0; e < n; ++e) xb[e] = x[e] * std::sqrt(std::max(0.0, -dc[e] / dv[e]));
    double l1 = params.l1, l2 = params.l2;
    while ((l2 - l1) / (l1 + l2) > params.bisection_tol) {
        const double lmid = 0.5 * (l2 + l1);
        const double inv = 1.0 / std::sqrt(lmid);
        double sum = volume.offset;
        for (size_t e = 0; e < n; ++e) {
            double v =
                fixed.empty() || fixed[e] < 0
                    ? std::max(0.0,
                               std::max(x[e] - params.move,
                                        std::min(1.0, std::min(x[e] + params.move, xb[e] * inv))))
                    : fixed[e];
            x_new[e] = v;
            sum += volume.weights[e] * v;
        }
        if (sum > target_sum)
            l1 = lmid;
        else
            l2 = lmid;
    }
    double change = 0;
    for (size_t e = 0; e < n; ++e) change = std::max(change, std::abs(x_new[e] - x[e]));
    return change;
}

}  // namespace fab::topopt
