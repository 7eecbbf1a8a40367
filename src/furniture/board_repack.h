// The exact strip engine (strip_search.h) on the boards of a finished plan. The raster docking of
// thesis 2.2.3.2 drives MinWastage (it is fast enough to dock thousands of designs); once a
// design is chosen, the parts it put on each board (as cut: joints, kerf) are handed to the
// overlap-minimisation search on exact no-fit polygons, starting from the raster layout itself,
// which shortens it along x, then along y; the board keeps whichever layout has the smaller
// bounding rectangle from its origin (the wastage of 2.2.2.3) and passes the exact check. A
// packing from scratch (nest.h) was tried first: on these few large parts its coarse raster
// start left bounding areas 0-30 % above the 0.5 mm raster's in a second. Runs are on move budgets,
// so the same seed gives the same plan.
#pragma once
#include <cstdint>
#include <vector>

#include "furniture/cutting_plan.h"
#include "furniture/deadline.h"
#include "furniture/final_plan.h"

namespace fab::furniture {

struct RepackParams {
    bool enabled = true;
    long max_moves = 50;  // moved copies per run of the strip search (x, then y)
    double room = 0.5;    // mm added across and along the start (the grid's rounding)
    // CPU seconds of the calling thread. A run normally ends on its moves well within this; some
    // inputs make single moves of the search slow (seen on loose rows of few parts): the cap then
    // ends the run, whose result may then depend on the machine's speed (not on its load).
    double run_seconds = 2;
    std::uint64_t seed = 1;
    double kerf = 0;  // mm: the parts are packed offset by half of it, as in the raster
};

// Exact check of a plan: the packed outlines (kerf-offset) of parts on the same board overlap
// by no positive area, and each lies inside its board.
struct PlanCheck {
    int overlapping_pairs = 0, outside = 0;
    bool ok() const { return !overlapping_pairs && !outside; }
};
PlanCheck check_plan(const std::vector<PlacedPart>& placed, const std::vector<BoardMm>& boards,
                     double kerf);

// Bounding area from the board's origin of each board's parts (mm²), and the plan's usage:
// part area over the sum of these (final_plan.h).
std::vector<double> board_box_areas(const std::vector<PlacedPart>& placed, int boards);
double plan_usage(const std::vector<PlacedPart>& placed, int boards);

struct RepackStats {
    int tried = 0, kept = 0;  // boards holding parts on which every strip run was tried; improved
};

// `plan` with each board repacked where the exact engine finds a smaller bounding area and the
// result passes check_plan; its `exact_boards` say which. `boards` are the boards the raster
// layout was made on (whole pixels, in mm). No run starts once `deadline` has passed.
FinalPlan repack_boards(const FinalPlan& plan, const std::vector<BoardMm>& boards,
                        const RepackParams& params, const Deadline& deadline = {},
                        RepackStats* stats = nullptr);

}  // namespace fab::furniture
