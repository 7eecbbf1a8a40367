// The ooze term M_i of the navigation cost (thesis 1.4.4) priced as the defect is: a string left
// by nozzle i only matters where it lands on another colour's plastic that is already there
// (the rule of ooze_analysis.h). The slice image is drawn from the beads (bead_colour_image):
// the layer below's beads of another colour where this layer has no bead of the nozzle's own
// colour stay in the static edge cost, with travel and seams. Over another colour's bead of
// this layer a string is buried if the bead comes later, so that part grows during the layer:
// after each printed stroke its bead is stamped into the carriage grid, shifted by every other
// nozzle's offset, and a carriage cell costs M_i more for each nozzle i over a bead of another
// colour printed so far (counted once per cell and nozzle). The search adds extra() to the
// static cost of an edge; both are >= 0, so every Dijkstra phase stays valid, and the printed
// set only changes between phases.
#pragma once
#include <cstdint>
#include <vector>

#include "core/bitmap.h"
#include "slicer/cleancolor/navigation_graph.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

// Calls f(i, j) for the pixels of `frame` under the stroke's bead (centres within width/2).
template <class F>
void for_each_bead_pixel(const GridFrame& frame, const Stroke& s, F&& f) {
    const size_t n = s.points.size();
    if (n == 0) return;
    const size_t segs = s.closed && n > 2 ? n : (n > 1 ? n - 1 : 1);
    for (size_t k = 0; k < segs; ++k)
        for_each_pixel_near_segment(frame, s.points[k], s.points[(k + 1) % n], s.width, f);
}

// What a nozzle of colour bit `own` is over at colour image pixel c (bit k: colour k in this
// slice, bit 4 + k: in the layer below): Below, another colour of the layer below that this
// slice does not cover with the nozzle's own (a string there stays on top); else Here, another
// colour of this slice; else None.
enum class Over : unsigned char { None, Below, Here };
inline Over over_other(unsigned c, unsigned own) {
    const unsigned here = c & 15u, below = c >> 4;
    if ((below & ~own) && !(here & own)) return Over::Below;
    return here & ~own ? Over::Here : Over::None;
}

// The slice image (bit c: colour c here, bit 4 + c: colour c in the layer below) drawn from the
// plastic instead of the regions: the beads of this layer's and the layer below's print paths,
// stamped with their width, rampart walls left out (the metric's rule, ooze_analysis.h). Drawn
// into `img`, whose storage is reused.
void bead_colour_image(const std::vector<Stroke>& here, const std::vector<Stroke>& below,
                       const GridFrame& lattice, Bitmap& img);

// Per carriage cell of a w × h grid, bit e: nozzle e (at colour pixel (i + si[e], j + sj[e]) of
// the slice's colour image, bit c: colour c here, bit 4 + c: below) over another colour of this
// slice where the layer below does not count already. Bits of nozzles past 7 are not kept.
std::vector<std::uint8_t> later_mismatch_bits(const Bitmap& colour, const std::vector<int>& si,
                                              const std::vector<int>& sj, int w, int h);

class PrintedPenalty {
  public:
    // Inactive (extra() is 0) unless params.printed_only and the graph has later bits.
    PrintedPenalty(const NavigationGraph& g, const NavigationInput& in,
                   const NavigationParams& params);
    bool active() const { return any_; }
    void clear();                    // nothing of the layer printed (start of a search)
    void add(const Stroke& stroke);  // the stroke's bead is there from now on (not the rampart)
    // Extra cost of edge e out of node `from`: M_i × cell over the cells it is priced on.
    float extra(int from, int e) const {
        const std::uint8_t kind = g_.edge_later[e];
        if (kind == 0) return 0;
        return edge_sum(from, g_.target[e]) * scale_[kind];
    }

  private:
    float edge_sum(int from, int to) const;

    const NavigationGraph& g_;
    const NavigationInput& in_;
    std::vector<Vec2> off_;
    double mismatch_ = 0;
    float scale_[3] = {0, 0, 0};      // per edge kind: resolution, divided by the discount
    float count_pen_[9] = {};         // penalty per mm of a cell with k nozzles over beads
    std::vector<std::uint8_t> over_;  // per cell: nozzles over a printed other-colour bead
    std::vector<float> ao_pen_;       // with visibility: per cell, Σ M_i × ao (per mm)
    std::vector<int> touched_;        // cells of over_ set
    bool enabled_ = false, any_ = false;
};

}  // namespace fab::cleancolor
