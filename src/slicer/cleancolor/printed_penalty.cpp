// Thesis 1.4.4, the ooze term of the edge cost, counted on the beads printed so far in the layer.
#include "slicer/cleancolor/printed_penalty.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

void bead_colour_image(const std::vector<Stroke>& here, const std::vector<Stroke>& below,
                       const GridFrame& lattice, Bitmap& img) {
    Bounds2 b;
    for (const auto* set : {&here, &below})
        for (const Stroke& s : *set)
            if (s.role != Role::Rampart)
                for (Vec2 q : s.points) {
                    b.add(q - Vec2{s.width, s.width});
                    b.add(q + Vec2{s.width, s.width});
                }
    img.frame = frame_on_lattice(b, lattice);
    img.data.assign(size_t(img.frame.width) * img.frame.height, 0);
    auto add = [&](const std::vector<Stroke>& set, int shift) {
        for (const Stroke& s : set) {
            if (s.role == Role::Rampart || s.extruder < 0 || s.extruder >= 4) continue;
            const std::uint8_t bit = std::uint8_t(1u << (s.extruder + shift));
            for_each_bead_pixel(img.frame, s, [&](int i, int j) { img.at(i, j) |= bit; });
        }
    };
    add(here, 0);
    add(below, 4);
}

std::vector<std::uint8_t> later_mismatch_bits(const Bitmap& colour, const std::vector<int>& si,
                                              const std::vector<int>& sj, int w, int h) {
    std::vector<std::uint8_t> bits(size_t(w) * h, 0);
    for (int e = 0; e < int(si.size()) && e < 8; ++e) {
        std::uint8_t later[256];
        for (unsigned c = 0; c < 256; ++c)
            later[c] = over_other(c, 1u << e) == Over::Here ? std::uint8_t(1u << e) : 0;
        for_each_shifted_row(colour, si[e], sj[e], w, h,
                             [&](int j, const std::uint8_t* src, int i0, int i1) {
                                 std::uint8_t* dst = bits.data() + size_t(j) * w;
                                 for (int i = i0; i < i1; ++i) dst[i] |= later[src[i]];
                             });
    }
    return bits;
}

PrintedPenalty::PrintedPenalty(const NavigationGraph& g, const NavigationInput& in,
                               const NavigationParams& p)
    : g_(g), in_(in), off_(in.offsets), mismatch_(p.mismatch) {
    if (off_.empty()) off_.push_back({0, 0});
    enabled_ = p.printed_only && !g.later.empty() && g.frame.width > 0;
    if (!enabled_) return;
    scale_[1] = float(p.resolution);
    scale_[2] = float(p.resolution / (p.discount_penalty ? p.rampart_discount : 1.0));
    mismatch_ = p.mismatch * (1 - std::clamp(p.future_weight, 0.0, 1.0));  // the rest of M_i
    for (int k = 1; k < 9; ++k) count_pen_[k] = count_pen_[k - 1] + float(mismatch_);
    over_.assign(g.later.size(), 0);
    if (in.ao) ao_pen_.assign(g.later.size(), 0.f);
}

void PrintedPenalty::clear() {
    for (int c : touched_) {
        over_[c] = 0;
        if (!ao_pen_.empty()) ao_pen_[c] = 0;
    }
    touched_.clear();
    any_ = false;
}

void PrintedPenalty::add(const Stroke& s) {
    if (!enabled_ || s.role == Role::Rampart || s.points.empty()) return;
    const int ne = std::min(int(off_.size()), 8);
    const int e = std::clamp(s.extruder, 0, int(off_.size()) - 1);
    const int w = g_.frame.width;
    const double res = g_.frame.pixel;
    for (int i = 0; i < ne; ++i) {
        if (i == e) continue;
        // Carriage cells whose nozzle i lies on the bead: the grid shifted by nozzle i's offset,
        // rounded to whole cells as the colour image is read.
        GridFrame fi = g_.frame;
        fi.origin =
            fi.origin + Vec2{res * std::round(off_[i].x / res), res * std::round(off_[i].y / res)};
        const std::uint8_t bit = std::uint8_t(1u << i);
        for_each_bead_pixel(fi, s, [&](int ci, int cj) {
            const int c = cj * w + ci;
            if (!(g_.later[c] & bit) || (over_[c] & bit)) return;
            if (over_[c] == 0) touched_.push_back(c);
            over_[c] |= bit;
            if (!ao_pen_.empty())
                ao_pen_[c] += float(mismatch_ * in_.ao(g_.frame.center(ci, cj) + off_[i]));
            any_ = true;
        });
    }
}

float PrintedPenalty::edge_sum(int from, int to) const {
    const int w = g_.frame.width;
    const int a = g_.cell[from], b = g_.cell[to];
    float m = 0;
    for_each_edge_cell(a % w, a / w, b % w, b / w, [&](int i, int j, int weight) {
        const size_t c = size_t(j) * w + i;
        m += float(weight) * (ao_pen_.empty() ? count_pen_[std::popcount(over_[c])] : ao_pen_[c]);
    });
    return m;
}

}  // namespace fab::cleancolor
