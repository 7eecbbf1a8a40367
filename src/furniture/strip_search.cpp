#include "furniture/strip_search.h"

#include <algorithm>
#include <cmath>

namespace fab::furniture {

StripState shrink_strip(const StripModel& m, StripState feasible, const StripSearchParams& params,
                        Rng& rng, SearchBudget& budget, const StripProgress& progress) {
    Separator separator(m, params.separator);
    StripState best = std::move(feasible);
    std::int64_t best_length = used_length(m, best);
    const double start = budget.max_moves >= 0 ? double(budget.moves) : budget.clock->seconds();
    double ratio = params.shrink_max;
    while (!budget.over()) {
        const std::int64_t target =
            std::min(best_length - 1, std::int64_t(std::floor(double(best_length) * (1 - ratio))));
        StripState s = best;
        if (separator.separate(s, target, rng, budget)) {
            best = std::move(s);
            best_length = used_length(m, best);
            if (progress) progress(best_length);
            continue;
        }
        if (ratio > params.shrink_min) {
            ratio = std::max(params.shrink_min, ratio * 0.5);
        } else {
            const double left = 1 - budget.fraction_used(start);
            ratio =
                params.shrink_min + (params.shrink_max - params.shrink_min) * left * rng.uniform();
        }
    }
    return best;
}

}  // namespace fab::furniture
