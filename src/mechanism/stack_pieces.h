// The connected pieces of a slab stack (part_geometry.h): each slab's section splits into
// polygons with holes; polygons of consecutive slabs that meet in z and overlap in plan belong to
// the same piece. Used to find chassis plates that no axle joins, and axle fragments left
// floating where other parts' sweeps cut an axle above and below.
#pragma once
#include <vector>

#include "mechanism/part_geometry.h"

namespace fab::mechanism {

struct StackPieces {
    struct Region {
        int slab = 0;
        Paths shape;
        int piece = 0;
    };
    std::vector<Region> regions;
    std::vector<double> volume;  // per piece, mm³
    int largest() const;
    // Whether one piece has material both in [za0, za1] and in [zb0, zb1].
    bool joins(double za0, double za1, double zb0, double zb1,
               const std::vector<Slab>& slabs) const;
};

StackPieces stack_pieces(const std::vector<Slab>& slabs);

// The stack with only the given piece kept (others removed from their slabs).
std::vector<Slab> keep_piece(const std::vector<Slab>& slabs, const StackPieces& pieces, int piece);

}  // namespace fab::mechanism
