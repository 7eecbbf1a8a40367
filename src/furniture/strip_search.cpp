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
    StripState from = best;  // where the next separation starts
    int failures = 0;
    std::int64_t target = 0;
    while (!budget.over()) {
        if (failures == 0)
            target = std::min(best_length - 1,
                              std::int64_t(std::floor(double(best_length) * (1 - ratio))));
        StripState s = from;
        if (separator.separate(s, target, rng, budget)) {
            best = std::move(s);
            best_length = used_length(m, best);
            from = best;
            failures = 0;
            if (progress) progress(best_length);
            continue;
        }
        // A failed separation goes on from its least overlapping state (a walk among nearly
        // feasible layouts of the same length) a few times before the length is given up.
        if (++failures < params.retries) {
            from = std::move(s);
            continue;
        }
        failures = 0;
        from = best;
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
