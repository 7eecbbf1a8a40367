// Height-fields of a layout (thesis 2.2.3.2, Figure 2.18): for dropping parts from the right,
// right[y] is one past the right-most occupied pixel of row y; for dropping from the top, top[x]
// is one past the highest occupied pixel of column x. Maintained as parts are added.
#pragma once
#include <algorithm>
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

// Maxima of a height-field over ranges in O(1), after O(n log L) set-up (a sparse table up to
// ranges of length L): the docking position of a part with few profile runs in O(#runs).
class RangeMax {
  public:
    // Ranges within f[0, n) of length <= max_len.
    void build(const std::vector<int>& f, int n, int max_len);
    // max f[a, a + len), 1 <= len <= max_len, a + len <= n.
    int max(int a, int len) const {
        const int j = 31 - __builtin_clz(unsigned(len));
        const int* t = level_.data() + size_t(j) * n_;
        return std::max(t[a], t[a + len - (1 << j)]);
    }

  private:
    int n_ = 0;
    std::vector<int> level_;  // level j: max f[i, i + 2^j)
};

// The same as dock_from_right / dock_from_top, from the profile runs; `rm` over hf.right
// (resp. hf.top) covering the part's rows (columns) and its longest run.
int dock_from_right(const RangeMax& rm, const RasterPart& p, int y);
int dock_from_top(const RangeMax& rm, const RasterPart& p, int x);

// Growth of the areas below both height-fields if `p` were added at (x, y).
long right_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y);
long top_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y);

// The same gains for a part docked in that direction (x from dock_from_right at row y, resp. y
// from dock_from_top at column x), in O(#spans of non-empty lines) from the prefix sums of
// hf.right (resp. hf.top): docked, every non-empty line lies beyond the height-field.
long docked_right_area_gain(const std::vector<long>& right_sums, const RasterPart& p, int x, int y);
long docked_top_area_gain(const std::vector<long>& top_sums, const RasterPart& p, int x, int y);

void add_part(HeightFields& hf, const RasterPart& p, int x, int y);

}  // namespace fab::furniture
