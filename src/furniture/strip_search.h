// Strip shrinking around the separator (after sparrow's exploration and compression phases): from
// a feasible layout, the strip is shortened by a ratio, the copies beyond its end pushed inside
// and the overlaps removed; a success is the new best, a failure halves the ratio; when the ratio
// is at its least the next try jumps again by a ratio that falls with the budget spent.
#pragma once
#include <functional>

#include "furniture/separator.h"

namespace fab::furniture {

struct StripSearchParams {
    SeparatorParams separator;
    double shrink_max = 0.01;    // first and largest shortening (fraction of the length)
    double shrink_min = 0.0005;  // least shortening tried
    int retries = 3;             // separations of one length, each from the last one's end
};

// Called with each shorter feasible length found (grid units).
using StripProgress = std::function<void(std::int64_t)>;

// `feasible` must have no overlap; returns the shortest feasible state found within the budget.
StripState shrink_strip(const StripModel& m, StripState feasible, const StripSearchParams& params,
                        Rng& rng, SearchBudget& budget, const StripProgress& progress = {});

}  // namespace fab::furniture
