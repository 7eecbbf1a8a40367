// The strip-packing instance on an integer grid for the overlap-minimisation search: every item
// in every allowed orientation as one shape (scaled, rounded, grown by half the spacing and by the
// rounding error when rounding was not exact), the no-fit polygons of all pairs, the copies.
#pragma once
#include <cstdint>
#include <vector>

#include "furniture/nest.h"
#include "furniture/nfp.h"

namespace fab::furniture {

struct StripShape {
    int kind = 0;  // index in NestInstance::items
    double rotation = 0;
    IRing ring;  // the grown polygon at the reference position, counter-clockwise
    IBox box;    // of `ring`
    IBox fit;    // reference positions keeping the exact polygon in [0, L] x [0, H] are
                 // [fit.x0, L - fit.x1] x [fit.y0, H - fit.y1]
};

struct StripModel {
    double scale = 1;         // grid units per instance unit
    std::int64_t height = 0;  // strip height in grid units (floor)
    std::vector<StripShape> shapes;
    std::vector<std::vector<int>> shapes_of_kind;
    std::vector<int> kind_of_copy;
    std::vector<double> copy_area;  // exact item area, instance units
    std::unique_ptr<NfpTable> nfps;
    int copies() const { return int(kind_of_copy.size()); }
};

// `spacing`: least distance between two parts (instance units).
StripModel build_strip_model(const NestInstance& inst, double spacing = 0);

// One layout on the grid: per copy its shape (orientation) and reference position.
struct StripState {
    std::vector<int> shape;
    std::vector<IPoint> pos;
};

// Grid units from x = 0 to the right end of the rightmost copy.
std::int64_t used_length(const StripModel& m, const StripState& s);

// Conversions with the instance's placements (copies in NestResult order: the order of
// `kind_of_copy`, i.e. items in order, each repeated `demand` times). Returns false when a
// placement has no matching shape.
bool state_from_result(const StripModel& m, const NestInstance& inst, const NestResult& r,
                       StripState& out);
NestResult result_from_state(const StripModel& m, const NestInstance& inst, const StripState& s);

}  // namespace fab::furniture
