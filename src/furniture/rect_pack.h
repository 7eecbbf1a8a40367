// Strip packing of axis-parallel rectangles by depth-first search on a skyline: the lowest,
// then bottom-most, free corner of the strip is filled with each remaining rectangle that fits
// there (either way round when a quarter turn is allowed), a corner no rectangle fits is given up
// as waste, and a branch ends when the waste exceeds the strip's slack. Lengths are tried from
// the area bound upwards, so a perfect packing (no waste: Hopper's instances) is found when the
// search reaches it within its node budget. Then a local search over orders decoded on a skyline
// finds short packings where the depth-first search finds none. Used by `nest` when every item
// is a rectangle.
#pragma once
#include <cstdint>
#include <optional>

#include "core/progress.h"
#include "furniture/nest.h"

namespace fab::furniture {

struct RectPackParams {
    long nodes_per_length = 200000;  // search nodes before the restarts of one length
    int restarts = 0;                // then searches in random orders, each of
    long restart_nodes = 5000;       // this many nodes
    double seconds = 1e300;          // no length is tried after this long
    double longest = 0;              // lengths tried up to this (instance units; 0: 1.1 x bound)
    // Then, unless that found a packing at the area bound, the skyline local search (an order of
    // the copies annealed, with depth-first repairs) in `chains` parallel chains until
    // `skyline_seconds` after the start, or for `skyline_evaluations` decodings per chain
    // (repeatable runs); neither: no skyline search.
    double skyline_seconds = 0;
    long skyline_evaluations = -1;
    int chains = 1;
    std::uint64_t seed = 1;
};

// True when every item of `inst` is an axis-parallel rectangle with sides and strip height
// whole multiples of 1/scale for some power of ten up to 10^6.
bool all_rectangles(const NestInstance& inst);

// A packing no longer than params.longest, or nothing.
std::optional<NestResult> pack_rectangles(const NestInstance& inst, const RectPackParams& params);

}  // namespace fab::furniture
