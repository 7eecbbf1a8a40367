// Thesis 1.4.4 "Navigation", the penalty M of the edge costs: per carriage cell, Σ_i Mi · ao at
// nozzle i's position, looked up in the colour image (its pixels on the same lattice as the
// carriage grid, nozzle i shifted by whole pixels: offsets are rounded to the resolution).
#include <algorithm>
#include <cmath>

#include "slicer/cleancolor/navigation_build.h"
#include "slicer/cleancolor/printed_penalty.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

namespace {

// Colours present per world pixel (bit e: colour e in this slice, bit 4 + e: in the one below),
// the slice image of 1.4.1.
// Written into `img`, `tmp` holding one colour at a time (both reused between layers).
void colour_image(const std::vector<Paths>& regions, const std::vector<Paths>& below,
                  const GridFrame& lattice, Bitmap& img, Bitmap& tmp) {
    Bounds2 b;
    for (const Paths& r : regions) b.add(bounds(r));
    for (const Paths& r : below) b.add(bounds(r));
    // Covering b, its pixels on the lattice's (whole-pixel shifts from the carriage grid).
    const GridFrame f = frame_on_lattice(b, lattice);
    img.frame = tmp.frame = f;
    img.data.assign(size_t(f.width) * f.height, 0);
    auto add = [&](const std::vector<Paths>& set, int shift) {
        for (int e = 0; e < int(set.size()) && e < 4; ++e) {
            if (set[e].empty()) continue;
            tmp.data.assign(img.data.size(), 0);
            rasterize_into(tmp, set[e]);
            const std::uint8_t bit = std::uint8_t(1u << (e + shift));
            for (size_t k = 0; k < tmp.data.size(); ++k)
                if (tmp.data[k]) img.data[k] |= bit;
        }
    };
    add(regions, 0);
    add(below, 4);
}

// dense: the count byte of a cell also has bit 7 set where some nozzle is over another
// colour's bead of this slice (printed_only: a later bit, see below), so that the edge
// costing reads one byte per cell; the counts stay below 8 (at most 4 nozzles).
void count_mismatches(GraphBuild& b) {
    NavigationScratch& sc = b.sc;
    const int w = b.w, h = b.h;
    sc.mismatches.assign(size_t(w) * h, 0);
    // The later bits in the same pass (later_mismatch_bits, nozzles up to 4 here).
    if (b.p.printed_only) b.g.later.assign(size_t(w) * h, 0);
    for (int e = 0; e < b.ne && e < 4; ++e) {
        std::uint8_t bad[256], later[256];
        const unsigned own = 1u << e;
        for (unsigned c = 0; c < 256; ++c) {
            const double wt = b.weight_over(c, own);
            bad[c] = wt == 1.0 ? 1 : wt > 0 ? 16 : 0;
            later[c] = over_other(c, own) == Over::Here ? std::uint8_t(own) : 0;
        }
        const bool with_later = b.p.printed_only;
        for_each_shifted_row(sc.colour, b.shift_i[e], b.shift_j[e], w, h,
                             [&](int j, const std::uint8_t* src, int i0, int i1) {
                                 std::uint8_t* dst = sc.mismatches.data() + size_t(j) * w;
                                 if (!with_later) {
                                     for (int i = i0; i < i1; ++i) dst[i] += bad[src[i]];
                                     return;
                                 }
                                 std::uint8_t* lat = b.g.later.data() + size_t(j) * w;
                                 for (int i = i0; i < i1; ++i) {
                                     const std::uint8_t l = later[src[i]];
                                     dst[i] =
                                         std::uint8_t(dst[i] + bad[src[i]]) | (l ? kLaterBit : 0);
                                     lat[i] |= l;
                                 }
                             });
    }
}

}  // namespace

// Weight of a nozzle over colour image pixel c: 1, future_weight (printed_only, another
// colour's bead of this layer, the rest added once printed), or 0.
double GraphBuild::weight_over(unsigned c, unsigned own) const {
    switch (over_other(c, own)) {
        case Over::Below:
            return 1.0;
        case Over::Here:
            return p.printed_only ? p.future_weight : 1.0;
        default:
            return 0.0;
    }
}

float GraphBuild::pen_at(int i, int j) {
    const size_t cell = size_t(j) * w + i;
    if (dense) return pen_of_count[sc.mismatches[cell] & ~kLaterBit];
    if (sc.pen_stamp[cell] == sc.generation) return sc.pen[cell];
    const GridFrame& f = g.frame;
    float sum = 0;
    for (int e = 0; e < ne; ++e) {
        // Over another colour of this slice, or of the one below where this slice will
        // not bury the string under the nozzle's own colour.
        const double wt = weight_over(sc.colour.get(i + shift_i[e], j + shift_j[e], 0), 1u << e);
        if (wt > 0) sum += float(wt * p.mismatch * (in.ao ? in.ao(f.center(i, j) + off[e]) : 1.0));
    }
    sc.pen_stamp[cell] = sc.generation;
    sc.pen[cell] = sum;
    return sum;
}

void penalty_grid(GraphBuild& b) {
    NavigationScratch& sc = b.sc;
    const NavigationParams& p = b.p;
    const GridFrame& f = b.g.frame;
    const int w = b.w, h = b.h;
    if (p.printed_only)
        bead_colour_image(b.in.strokes, b.in.strokes_below, f, sc.colour);
    else
        colour_image(b.in.regions, b.in.regions_below, f, sc.colour, sc.colour_tmp);
    b.shift_i.assign(b.ne, 0), b.shift_j.assign(b.ne, 0);
    for (int e = 0; e < b.ne; ++e) {
        b.shift_i[e] =
            int(std::lround((f.origin.x + b.off[e].x - sc.colour.frame.origin.x) / b.res));
        b.shift_j[e] =
            int(std::lround((f.origin.y + b.off[e].y - sc.colour.frame.origin.y) / b.res));
    }
    if (sc.pen.size() < size_t(w) * h) {
        sc.pen.resize(size_t(w) * h);
        sc.pen_stamp.resize(size_t(w) * h, 0);
    }
    if (++sc.generation == 0) {  // wrapped: forget every stamp
        std::fill(sc.pen_stamp.begin(), sc.pen_stamp.end(), 0);
        sc.generation = 1;
    }
    // Without visibility the penalty only depends on how many nozzles are over a mismatching
    // colour: counted for the whole grid in one row-major pass (a byte per cell), the edge
    // costing then reads a small grid instead of filling a lazy float cache at random.
    b.dense = !b.in.ao && b.ne <= 4;
    // A count byte: nozzles over a mismatch counted in full (low nibble) and, printed_only, over
    // another colour's bead of this layer (high nibble, future_weight of it here).
    float full[16] = {0};
    for (int k = 1; k < 16; ++k) full[k] = full[k - 1] + float(p.mismatch);
    const float future = float(p.mismatch * p.future_weight);
    for (int k = 0; k < 256; ++k) b.pen_of_count[k] = full[k & 15] + float(k >> 4) * future;
    if (b.dense) count_mismatches(b);
    if (p.printed_only && !b.dense)
        b.g.later = later_mismatch_bits(sc.colour, b.shift_i, b.shift_j, w, h);
}

}  // namespace fab::cleancolor
