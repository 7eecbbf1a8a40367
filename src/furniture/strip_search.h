// Strip shrinking around the separator, after sparrow's exploration and compression phases
// (Gardeyn & Wauters 2025). Exploration: from the best feasible layout the strip is shortened by
// a ratio (halved after each failure, down to a least one), the copies right of a random split
// shifted left by as much, and the overlaps removed; at the least ratio a failed separation joins
// a pool of nearly feasible layouts, one of which (the less overlapping the likelier) is
// disrupted by swapping two large copies and separated again.
// Compression: shortenings by a ratio falling with the budget spent, each from the best layout.
// Optionally (explore_stall, off by default: measured worse on shirts) a stalled exploration
// hands over to a compression burst for a while.
#pragma once
#include <functional>

#include "furniture/separator.h"

namespace fab::furniture {

struct StripSearchParams {
    SeparatorParams separator;
    double explore_share = 0.8;    // of the budget for exploration, the rest compresses
    double explore_max = 0.01;     // first shortening of the exploration (fraction of length),
    double explore_min = 0.002;    // halved after each failure down to this
    double compress_max = 0.001;   // compression's first shortening
    double compress_min = 0.0001;  // and its last
    double explore_fresh = 0;      // of failures at the least ratio: retried from the best
    double pool_spread = 0.25;     // std. deviation of the pool pick (fraction of the pool)
    double large_share = 0.5;      // disrupted copies: among the largest, this share of area
    bool carry_covered = false;    // the copies a swapped copy lands on move into its old room
    // An exploration that found no shorter layout for this share of the budget hands over to a
    // compression from the best for `stall_compress` of the budget, then explores again from
    // the compressed layout (0: the exploration runs its whole share).
    // The exploration's least ratio is multiplied by `stall_floor` at each stall.
    double explore_stall = 0;
    double stall_compress = 0.05;
    double stall_floor = 1;
    long disrupted_moves = 0;  // > 0: most moves for separating a disrupted layout
};

// Called with each shorter feasible length found (grid units).
using StripProgress = std::function<void(std::int64_t)>;

// What the separations of a search started from, what they cost and how many ended feasible and
// shorter: for measuring the search's rules.
struct StripSearchStats {
    enum Origin { explore_from_best, explore_disrupted, compression, origins };
    long tries[origins] = {}, successes[origins] = {}, moves[origins] = {};
};

// `feasible` must have no overlap; returns the shortest feasible state found within the budget.
StripState shrink_strip(const StripModel& m, StripState feasible, const StripSearchParams& params,
                        Rng& rng, SearchBudget& budget, const StripProgress& progress = {},
                        StripSearchStats* stats = nullptr);

// shrink_strip in two calls, so that chains can trade layouts in between: the exploration up to
// explore_share of the budget, then the compression to its end (each with a separator of its
// own, so its guided-local-search weights start afresh).
StripState explore_strip(const StripModel& m, StripState feasible, const StripSearchParams& params,
                         Rng& rng, SearchBudget& budget, const StripProgress& progress = {},
                         StripSearchStats* stats = nullptr);
StripState compress_strip(const StripModel& m, StripState best, const StripSearchParams& params,
                          Rng& rng, SearchBudget& budget, const StripProgress& progress = {},
                          StripSearchStats* stats = nullptr);

// `s` shortened to `length`: copies whose box centre lies right of `split` move left by the
// difference (then they may overlap the others), the rest stay.
StripState shortened(const StripModel& m, const StripState& s, std::int64_t length,
                     std::int64_t split);

}  // namespace fab::furniture
