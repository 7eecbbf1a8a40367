// Seeded random mechanisms for property tests and sweeps: linkages, scissor chains, gear trains,
// crank-sliders and mixes of them, written in our JSON scene format (so they pass the same reader
// and checks as a user's file). The same (family, seed) always gives the same text.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/json_io.h"

namespace fab::mechanism {

// fourbar, fourbars, scissor, scissor_lift, gear_train, gear_zigzag, crank_slider, seesaw,
// watt, shared_pin, cranks, mix.
const std::vector<std::string>& generator_families();

// Throws std::invalid_argument for an unknown family.
Json generate_scene(const std::string& family, std::uint64_t seed);

}  // namespace fab::mechanism
