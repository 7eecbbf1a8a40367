// Overlap minimisation at a fixed strip length: the copies of a layout that may overlap are moved,
// one at a time, to the position and orientation of least weighted penetration among random
// samples refined by exact line searches along x and y, and the weights of pairs that stay in
// collision grow (guided local search), until no pair overlaps. The approach of Egeblad et al.
// and Umetani/Imamichi, as refined by sparrow (Gardeyn & Wauters 2025); here on exact integer
// no-fit polygons, the penetration depth as the collision measure.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "core/progress.h"
#include "furniture/copy_grid.h"
#include "furniture/random.h"
#include "furniture/strip_model.h"

namespace fab::furniture {

struct SeparatorParams {
    int global_samples = 40;  // positions drawn anywhere in the strip for a colliding copy
    int local_samples = 20;   // drawn near its current position
    int descents = 3;         // best samples refined by line searches (with the current place)
    int strikes = 3;          // restarts from the least overlapping state before giving up
    int patience = 100;       // sweeps without a new least overlap that make a strike
    double weight_low = 1.2, weight_high = 2.0;  // growth of a colliding pair's weight
    double weight_decay = 0.95;                  // shrink of a separated pair's weight (>= 1)
    int rounds = 4;                              // alternating x/y line searches refining a move
    double reach = 4;          // line searches look this many shape sizes either way
    double epsilon = 0.01;     // least value of a collision, in diameters
    int line_candidates = 16;  // nearest crossings evaluated by one line search
    // Sweeps made from the same state each round (in parallel, each with its own random order
    // and samples); the one of least weighted overlap is kept (sparrow's workers).
    int workers = 1;
};

// Work and time: `max_moves` >= 0 counts moved copies, `until` is on the clock.
struct SearchBudget {
    const Stopwatch* clock = nullptr;
    double until = 0;
    long max_moves = -1;
    long moves = 0;
    // The moves, when counted, and the clock both end the search (`until` = infinity for runs
    // that must repeat).
    bool over() const {
        return (max_moves >= 0 && moves >= max_moves) || clock->seconds() >= until;
    }
    // Where the search is and where it ends, in moves when counted, else in seconds.
    double position() const { return max_moves >= 0 ? double(moves) : clock->seconds(); }
    double end() const { return max_moves >= 0 ? double(max_moves) : until; }
    // In [0, 1]: how far the position is from `from` to `to` (the end by default).
    double fraction_used(double from, double to) const;
    double fraction_used(double from) const { return fraction_used(from, end()); }
};

class Separator {
  public:
    Separator(const StripModel& model, const SeparatorParams& params);
    // Moves the copies of `s` inside [0, length] x [0, H] (grid units) until none overlaps:
    // true then; false when the strikes or the budget ran out (`s` is then the least
    // overlapping state found).
    bool separate(StripState& s, std::int64_t length, Rng& rng, SearchBudget& budget);
    // The total (unweighted) overlap of the state the last separation ended with.
    double least_overlap() const { return least_; }

  private:
    struct Candidate {
        int shape = 0;
        IPoint pos;
        double value = 0;
    };
    double collision_value(double depth, int a, int b) const;
    double wall_value(int shape, IPoint q) const;
    bool in_collision(int i) const;
    double evaluate(int i, int shape, IPoint q, double cutoff) const;
    void move(int i, Rng& rng);
    void line_search(int i, int axis, Candidate& best) const;
    void escape(int i, Candidate& c) const;
    IPoint clamp_into(int shape, IPoint q) const;
    void refresh(int i);
    void refresh_all();
    double total_overlap() const;
    double weighted_overlap() const;
    void update_weights();
    int sweep(Rng& rng, SearchBudget& budget);
    void sweep_best_of(Rng& rng, SearchBudget& budget);
    void load(const Separator& from);

    const StripModel& m_;
    SeparatorParams p_;
    int n_ = 0;
    std::int64_t length_ = 0;
    double least_ = 0;
    StripState* s_ = nullptr;
    std::vector<double> overlap_, weight_;      // n x n, symmetric
    std::vector<double> root_area_, diameter_;  // per shape
    struct Pair {
        double floor, factor;  // of collision_value
    };
    std::vector<Pair> pair_;        // per ordered pair of shapes
    std::vector<IBox> placed_box_;  // per copy, where it is
    std::vector<double> wall_;      // per copy, its collision with the right end
    std::int64_t cell_ = 1;         // of the grid
    CopyGrid grid_;                 // the copies' boxes
    mutable std::vector<double> crossings_;
    mutable std::vector<std::int64_t> values_;
    // The workers of sweep_best_of, each with its own copy of the state.
    std::vector<std::unique_ptr<Separator>> workers_;
    std::vector<StripState> worker_states_;
};

}  // namespace fab::furniture
