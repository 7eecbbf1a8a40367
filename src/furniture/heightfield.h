// Height-fields of a layout (thesis 2.2.3.2, Figure 2.18): for dropping parts from the right,
// right[y] is one past the right-most occupied pixel of row y; for dropping from the top, top[x]
// is one past the highest occupied pixel of column x. Maintained as parts are added.
#pragma once
#include <vector>

#include "furniture/raster_part.h"

namespace fab::furniture {

struct HeightFields {
    std::vector<int> right;  // per board row
    std::vector<int> top;    // per board column
    long right_area = 0, top_area = 0;

    HeightFields() = default;
    HeightFields(int board_w, int board_h) : right(board_h, 0), top(board_w, 0) {}
};

// ComputeDockingPosition: where a part dropped from the right at row y (resp. from the top at
// column x) comes to rest against the layout, in O(part height) (resp. O(part width)).
int dock_from_right(const HeightFields& hf, const RasterPart& p, int y);
int dock_from_top(const HeightFields& hf, const RasterPart& p, int x);

// Growth of the areas below both height-fields if `p` were added at (x, y).
long right_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y);
long top_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y);

void add_part(HeightFields& hf, const RasterPart& p, int x, int y);

}  // namespace fab::furniture
