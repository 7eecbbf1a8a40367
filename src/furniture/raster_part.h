// Parts as bitmaps in material space (thesis 2.2.3, "Bitmaps"): each outline is rasterised at
// `pixel` mm per pixel in each allowed orientation, conservatively (a pixel is set when its square
// overlaps the part's interior), so parts whose pixels are disjoint never overlap.
#pragma once
#include <span>
#include <vector>

#include "core/polygon.h"

namespace fab::furniture {

// Half-open pixel runs [x0, x1, x2, x3, ...) of every line (row or column) of a bitmap, stored
// contiguously: line i holds values [start[i], start[i + 1]) of `v`.
struct RunLines {
    std::vector<int> start{0};
    std::vector<int> v;
    int size() const { return int(start.size()) - 1; }
    std::span<const int> operator[](int i) const {
        return {v.data() + start[i], size_t(start[i + 1] - start[i])};
    }
    void end_line() { start.push_back(int(v.size())); }
};

// One orientation of one part: a w x h bitmap stored as row runs, with the four profiles the
// docking height-fields need (per-orientation precomputed bottom/left/top/right profiles).
struct RasterPart {
    int w = 0, h = 0;
    long pixels = 0;               // set pixels
    RunLines runs;                 // per row
    RunLines col_runs;             // per column
    std::vector<int> left, right;  // per row: first set x, last set x + 1 (w, 0 if empty)
    std::vector<int> bottom, top;  // per column: first set y, last set y + 1
    // The same profiles with empty lines pushed out of reach (+/- kFar), so the height-field
    // loops need no test and vectorise.
    std::vector<int> left_far, right_far, bottom_far, top_far;
    static constexpr int kFar = 1 << 29;
    // The non-empty constant stretches of left_far (per row) and bottom_far (per column): a
    // rectangle with a few finger-joint tabs has few, so docking costs O(#runs) per drop.
    struct Run {
        int k0, len, value;
    };
    std::vector<Run> left_runs, bottom_runs;
    // Stretches of non-empty rows (columns), and the sums of right (top) over them: the area
    // gain of a part docked in the drop direction from height-field prefix sums.
    std::vector<Run> row_spans, col_spans;
    long right_sum = 0, top_sum = 0;
    double rotation_deg = 0;  // rotation applied to the outline (CCW about origin)
    bool full = false;        // every pixel of the w x h box is set (a rectangle)
    Vec2 offset;              // outline coords (after rotation) of pixel (0,0)'s corner
    int same_as = -1;         // an earlier orientation with the very same bitmap (docking skips it)
    bool at(int x, int y) const;
};

struct PartRasters {
    std::vector<RasterPart> orientations;  // one per allowed orientation
    double area = 0;                       // exact outline area
};

// Rasterises `outline` (outers CCW, holes CW) for each rotation in degrees.
RasterPart rasterize_part(const Paths& outline, double pixel, double rotation_deg);
PartRasters rasterize_orientations(const Paths& outline, double pixel,
                                   const std::vector<double>& rotations_deg);

// The placement of a rasterised part at pixel (x, y) as "rotate, then translate" in outline units.
Vec2 placement_translation(const RasterPart& r, double pixel, int x, int y);

}  // namespace fab::furniture
