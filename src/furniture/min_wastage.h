// MinWastage (thesis 2.2.3, Algorithm 2): G rounds; in each, every kept design explores docking
// orders (ExploreOrderings, several threads) and improves its parameters from each order
// (ImproveDesign); the K best (design, order) pairs are kept. Threads run in parallel (TBB) and
// each has its own random stream derived from the seed, so results do not depend on the thread
// count.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "furniture/explorer.h"
#include "furniture/final_plan.h"

namespace fab::furniture {

struct MinWastageParams {
    int rounds = 3;        // G
    int keep = 4;          // K (--suggestions)
    int explorations = 2;  // exploration threads per kept design and round
    std::uint64_t seed = 1;
    ExplorationParams exploration;
};

struct Suggestion {
    std::vector<double> x;
    std::vector<int> order;
    Layout layout;
    FinalPlan plan;  // the parts as cut at `layout`: filled for the result's suggestions
    double usage() const { return layout.usage(); }
};

struct MinWastageResult {
    std::vector<Suggestion> suggestions;  // best first, each with its finished plan
    Suggestion initial;         // the starting design with the best order of G x T explorations
    double usage_identity = 0;  // starting design docked in identity order
    long dockings = 0, slides = 0, tasks = 0;
};

// Called after each finished exploration task with (tasks done, tasks planned, best usage).
using MinWastageProgress = std::function<void(long, long, double)>;

MinWastageResult min_wastage(const Design& design, const std::vector<Board>& boards,
                             const MinWastageParams& params,
                             const MinWastageProgress& progress = {});

}  // namespace fab::furniture
