// Nesting as laser-cutter users need it: parts with holes, copies and allowed rotations, on
// sheets of given sizes (bin packing: fewest sheets, then the largest free rectangle on the last
// one), small parts inside the holes of big ones. Each copy in turn is dropped at the leftmost,
// then lowest, free position of the first sheet that holds it (exact no-fit polygons of the
// outers, inner-fit polygons of the holes: the placer of SVGnest/Deepnest, on integers); the
// orders of the copies are searched; then the exact strip engine (nest.h) repacks the last sheets
// where it needs fewer sheets or leaves a longer free strip.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/polygon.h"

namespace fab::furniture {

struct SheetPart {
    std::string name, file;  // file: where the part came from (error messages)
    Paths shape;             // mm: outer counter-clockwise first, holes clockwise
    int copies = 1;
    std::vector<double> rotations{0};  // allowed, degrees counter-clockwise
};

struct SheetKind {
    double w = 0, h = 0;  // mm
    int count = -1;       // sheets of this size available; -1: as many as needed
};

struct SheetParams {
    double spacing = 0;     // mm, least distance between parts
    double margin = 0;      // mm, least distance from a part to the sheet's edge
    double simplify = 0.1;  // mm: placement outlines may be up to this much larger
    int hull_above = 64;  // outlines with more vertices are placed by their convex hull (0: never)
    bool part_in_part = true;
    double seconds = 10;
    long max_orders = -1;  // orders tried per search (repeatable runs); -1: the time decides
    std::uint64_t seed = 1;
    int chains = 2;            // order searches run in parallel
    bool strip_engine = true;  // on the clock only (not with max_orders)
};

struct SheetPlacement {
    int part = 0;  // index in the parts
    int sheet = 0;
    double rotation = 0;  // degrees, about the origin, then the translation
    Vec2 translation;
    int host = -1;  // the placement in whose hole this one lies
};

struct FreeRect {
    double x = 0, y = 0, w = 0, h = 0;
    double area() const { return w * h; }
};

struct SheetLayout {
    std::vector<int> sheets;                 // the kind of each sheet used
    std::vector<SheetPlacement> placements;  // every copy of every part
    FreeRect remnant;                        // the largest free rectangle right of or above
                                             // the parts of the last sheet (within the margin)
    double usage = 0;                        // part area / area of the sheets used
    long orders = 0;                         // orders of copies tried
    int repacked = 0;                        // sheets the strip engine repacked
    double seconds = 0;
};

// Called with (seconds elapsed, sheets, remnant area in mm²) of the best layout so far.
using SheetProgress = std::function<void(double, int, double)>;

// InputError naming the part's file when a part fits on no sheet in any allowed rotation.
void check_sheet_parts(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
                       const SheetParams& p);

// Copies drawn several times (the same contours translated) become one part with more copies.
std::vector<SheetPart> merge_identical(std::vector<SheetPart> parts);

SheetLayout nest_sheets(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
                        const SheetParams& p, const SheetProgress& progress = {});

// The placed part (mm).
Paths placed_part(const SheetPart& part, const SheetPlacement& pl);

// Fewest sheets by area: the kinds in order, each as often as available.
int sheets_by_area(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds);

struct SheetCheck {
    int overlapping_pairs = 0, too_close_pairs = 0, outside = 0, missing = 0;
    bool ok() const { return !overlapping_pairs && !too_close_pairs && !outside && !missing; }
};
// Exact check with Clipper on the placed outlines (holes are free space).
SheetCheck check_sheet_layout(const std::vector<SheetPart>& parts,
                              const std::vector<SheetKind>& kinds, const SheetLayout& l,
                              const SheetParams& p);

}  // namespace fab::furniture
