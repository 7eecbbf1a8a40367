// Shelf synthesis (thesis 3.3.1, Algorithm 10): a horizontal plank under each item, then greedy
// snapping of plank ends (to other planks or to the ground) by least wood added until every end
// is held and the shelf stands. With a random generator, operations are drawn at random with
// probability favouring less wood ("Generating variations").
#pragma once
#include <cstdint>
#include <random>

#include "shelf/feasibility.h"
#include "shelf/snapping.h"
#include "shelf/spec.h"

namespace fab::shelf {

struct SynthesisParams {
    SnapParams snap;
    StabilityParams stability;
    double min_horizontal = 50;          // mm
    double end_margin = 18;              // mm of plank left beyond the items at each end
    double variation_temperature = 150;  // mm of wood: weight exp(-(cost - best) / T)
    int max_stability_pillars = 20;
};

struct SynthesisStats {
    int operations = 0;
    int merges = 0, verticals = 0, butts = 0, pillars = 0;
    bool stable = false;
};

// The shelf state after the first step: one horizontal plank under each item (items side by side
// at one level share a plank). Throws InputError naming an item no plank can go under.
Shelf initial_shelf(const Spec& spec, const SynthesisParams& p = {});

// Algorithm 10. `rng` null: always the cheapest operation; otherwise random variations.
// Throws InputError naming the item whose plank cannot be held.
Shelf synthesize(const Spec& spec, const SynthesisParams& p = {}, std::mt19937_64* rng = nullptr,
                 SynthesisStats* stats = nullptr);

// A random variation; a draw that paints itself into a corner (an end no operation can hold any
// more) is retried with the generator's next numbers, up to `attempts` times.
Shelf synthesize_variation(const Spec& spec, std::mt19937_64& rng, const SynthesisParams& p = {},
                           int attempts = 10);

// Algorithm 10, and when the greedy choice paints itself into a corner (or ends with a shelf that
// does not stand), the least-wood stable one of up to `attempts` random variations (low
// temperature, fixed seed: repeatable). When none succeeds: the greedy's shelf, or its
// InputError.
Shelf synthesize_robust(const Spec& spec, const SynthesisParams& p = {}, int attempts = 30,
                        bool* used_variation = nullptr);

// The baseline: one plank per item on two pillars of its own.
Shelf naive_shelf(const Spec& spec, const SynthesisParams& p = {});

double wood_length(const Shelf& s);

// The names of the items resting on `plank`, quoted and comma-separated ("" when none).
std::string item_names(const Shelf& s, int plank);

// Every valid snapping operation on the free ends of `s`, cheapest first (one per end and target).
// The valid snaps of one free end: onto each plank, then to the ground, in that order.
std::vector<SnapOp> edge_operations(const Shelf& s, Edge e, const SnapParams& p = {});
std::vector<SnapOp> all_operations(const Shelf& s, const SnapParams& p = {});
// Pillars under ends held only by butt joints, for groups that do not stand (or not stably).
void make_stable(Shelf& s, const SynthesisParams& p = {},
                 SynthesisStats* stats = nullptr);  // mm of plank, the sum of all plank lengths

// A uniform double in [0, 1) from the generator's raw output (same bytes on every platform).
inline double uniform01(std::mt19937_64& g) {
    return double(g() >> 11) * 0x1.0p-53;
}

}  // namespace fab::shelf
