// The last step of `fabsynth nest`: the raster layout, made of conservative bitmaps, leaves gaps
// of up to a pixel along slanted edges. Here the placed polygons themselves are slid left, then
// down, one at a time in order of their left edge, each as far as it goes without any overlap of
// positive area (bisection on the exact Clipper test) and without leaving [0, L] x [0, H]; the
// strip shortens when the chains of contacts across it close up.
#pragma once
#include "furniture/nest.h"

namespace fab::furniture {

struct ExactSlideParams {
    int rounds = 3;          // left/down sweeps over all copies
    double reach = 3;        // longest move tried, in pixels of the raster
    int bisections = 24;     // steps of the search for the farthest free position
    double seconds = 1e300;  // no sweep starts after this long
};

// Moves the placements of `r` (a valid layout of `inst`, raster scale r.pixel) and updates its
// length and density. Returns how much shorter the strip got.
double slide_exact(const NestInstance& inst, NestResult& r, const ExactSlideParams& params = {});

}  // namespace fab::furniture
