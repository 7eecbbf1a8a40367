// The finished plan of one suggestion: the parts as cut (joints added, drill marks) placed exactly
// where MinWastage's layout puts them. Made once, by the optimiser, from the same rasters its
// layout was found on; the writers only write it (furniture_output.h).
#pragma once
#include <string>
#include <vector>

#include "furniture/cutting_plan.h"
#include "furniture/design.h"
#include "furniture/joints.h"
#include "furniture/layout.h"

namespace fab::furniture {

struct FinalPlan {
    std::vector<PartGeometry> geometry;  // with joints
    std::vector<PlacedPart> placed;
    Layout layout;                   // the raster layout MinWastage found
    std::vector<char> exact_boards;  // per board: repacked by the exact engine (board_repack.h),
                                     // its parts then lie elsewhere than in `layout`
    double usage = 0;                // exact: part area / bounding areas, with joints
    JointedParts joints;
    bool empty() const { return placed.empty(); }
};

struct ExplorationParams;

// The plan of design `x` laid out as `layout` (found on the rasters of `params`); throws
// std::logic_error when the layout does not hold those rasters (it was made from them).
FinalPlan make_final_plan(const Design& d, const std::vector<Board>& boards,
                          const ExplorationParams& params, const std::vector<double>& x,
                          const std::vector<int>& order, const Layout& layout);

}  // namespace fab::furniture
