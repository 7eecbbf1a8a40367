// Seeded random walls for property tests and sweeps: boxes of random size (150-450 mm wide and
// tall, up to the plank width deep) anywhere on a wall that may have a window, sockets and other
// zones to keep clear (a radiator, a switch). The same seed gives the same spec on every platform
// (only the generator's raw 64-bit output is used).
#pragma once
#include <cstdint>

#include "core/json_io.h"
#include "shelf/spec.h"

namespace fab::shelf {

struct RandomWallParams {
    int items = 20;
    double wall_width = 2000, wall_height = 2400, room_depth = 600;  // mm
    double min_size = 150, max_size = 450;                           // item width and height
    double min_depth = 150;      // item depth, up to the plank width
    double window_chance = 0.5;  // one window (kept clear 400 mm out from the wall)
    int max_sockets = 3;         // kept clear 100 mm out, near the floor or at desk height
    int max_other_zones = 2;     // a radiator or a light switch
    double item_density_kg_per_litre = 0.6;  // books and boxes (every other item has no mass_kg)
    // Room for a plank under every item (footprint x plank width from the wall x this depth);
    // 0: boxes anywhere, so that a plank often cannot go under one.
    double slab_clearance = 40;
};

// A wall as a spec document (what `fabsynth shelf` reads).
Json random_wall_json(std::uint64_t seed, const RandomWallParams& p = {});
// The same, parsed (and validated) as a Spec.
Spec random_wall(std::uint64_t seed, const RandomWallParams& p = {});

}  // namespace fab::shelf
