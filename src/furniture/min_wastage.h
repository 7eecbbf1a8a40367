// MinWastage (thesis 2.2.3, Algorithm 2): G rounds; in each, every kept design explores docking
// orders (ExploreOrderings, several threads) and improves its parameters from each order
// (ImproveDesign); the K best (design, order) pairs are kept. Threads run in parallel (TBB) and
// each has its own random stream derived from the seed, so results do not depend on the thread
// count. The kept designs' plans are then repacked board by board by the exact engine
// (board_repack.h) and ranked by the usage of the plan that is cut. With a time limit, each
// loop ends with what it holds once its share of the limit has passed, and the result says so.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "furniture/board_repack.h"
#include "furniture/explorer.h"
#include "furniture/final_plan.h"

namespace fab::furniture {

struct MinWastageParams {
    int rounds = 3;        // G
    int keep = 4;          // K (--suggestions)
    int explorations = 2;  // exploration threads per kept design and round
    std::uint64_t seed = 1;
    ExplorationParams exploration;
    RepackParams repack;  // its seed is derived from `seed`
    double seconds = 0;   // time limit of the whole run (0: none; the budgets above end it)
};

struct Suggestion {
    std::vector<double> x;
    std::vector<int> order;
    Layout layout;
    FinalPlan plan;  // the parts as cut, from `layout`: filled for the result's suggestions
    double usage() const { return layout.usage(); }  // of the raster layout (the search's)
};

struct MinWastageResult {
    std::vector<Suggestion> suggestions;  // best first, each with its finished plan
    Suggestion initial;         // the starting design with the best order of G x T explorations
    double usage_identity = 0;  // starting design docked in identity order
    long dockings = 0, slides = 0, tasks = 0, tasks_planned = 0;
    int boards_repacked = 0;               // boards whose exact packing was kept
    int repacks = 0, repacks_planned = 0;  // boards (of all suggestions) the exact engine tried
    bool time_limit_hit = false;
    std::string stop;  // why the run ended, one line
};

struct MinWastageStatus {
    const char* stage = "";  // "search" (MinWastage's rounds) or "exact" (board repacking)
    long done = 0, planned = 0;
    double usage = 0;  // best usage so far (raster layouts while searching, plans after)
    double seconds = 0;
};
// Called after each exploration task and each board repacked.
using MinWastageProgress = std::function<void(const MinWastageStatus&)>;

MinWastageResult min_wastage(const Design& design, const std::vector<Board>& boards,
                             const MinWastageParams& params,
                             const MinWastageProgress& progress = {});

}  // namespace fab::furniture
