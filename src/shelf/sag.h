// Sag of the horizontal planks under their items (issue 26): each plank is a beam on the vertical
// planks under it (and the butt joints at its ends), loaded by its items (spread over their
// footprint), its own weight and the verticals standing on it; loads flow top-down into the
// verticals. Each span between two supports is taken as simply supported (conservative for
// continuous planks: it ignores the help of the neighbouring spans), each overhang as a cantilever
// from its support. Deflection from the Euler-Bernoulli beam formulas with I = w t^3 / 12 (plank
// laid flat) and the material's modulus.
//
// Allowed deflection: span / 360 by default. It is the building-code limit for members under live
// load, and what most shelf calculators (e.g. the Sagulator) accept as "not noticeable" for a shelf
// loaded once; their stricter 0.02 in per foot (span / 600) is for the slow creep of wood under a
// load that stays for years, which an elastic check cannot see. A cantilever of length c is held to
// 2c / 360 (half of a span 2c). Both are per material (`limit_ratio`) so a spec can choose.
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "shelf/plank.h"

namespace fab::shelf {

// pine (E 9 GPa, 0.50 g/cm^3), birch_plywood (E 7 GPa in bending across its plies, 0.68),
// mdf (E 3 GPa, 0.75); empty when the name is unknown.
bool default_material(const std::string& name, Material& out);
// "material": "mdf" or {"name", "modulus_mpa", "density", "limit_ratio"} (over the named or pine
// defaults). Throws InputError naming `file`.
Material read_material(const Json& j, const std::string& file);
Json material_json(const Material& m);

struct SpanSag {
    int plank = 0;
    double from = 0, to = 0;  // mm along the plank's length axis (world coordinates)
    bool cantilever = false;
    double load_kg = 0;        // everything on this span (items, wood, planks standing on it)
    double deflection_mm = 0;  // the largest along the span (at the tip of a cantilever)
    double allowed_mm = 0;
    double span() const { return to - from; }
    bool ok() const { return deflection_mm <= allowed_mm + 1e-9; }
};

struct SagReport {
    std::vector<SpanSag> spans;
    bool ok = true;
    double worst_ratio = 0;  // max deflection / allowed
};

SagReport check_sag(const Shelf& s, const Material& m);

// Adds a vertical plank (to the floor or onto a plank below, in a clear column) at the middle of
// the worst span past its limit, or as close to it as the items below allow, until every span
// passes or no column is clear. Returns how many were added; `left` the spans still failing.
int add_sag_pillars(Shelf& s, const Material& m, int max_pillars = 20, int* left = nullptr);

// add_sag_pillars with the shelf's own material, then plank ids and the editing constraints
// (shelf_constraints) renewed: what every shelf handed out gets (the search's, each variation,
// an edited shelf once its drag is over). Returns the props added; `left` the spans still failing.
int prop_sagging_spans(Shelf& s, int* left = nullptr);

Json sag_json(const SagReport& r);

}  // namespace fab::shelf
