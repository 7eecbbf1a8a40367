// `fabsynth nest`: the packing engine alone (docking + ordering exploration) on strip-packing
// instances (jagua-rs/sparrow JSON: strip_height, items with demand, allowed_orientations and a
// polygon). Fixed strip height, minimise the length; results validated exactly with polygons.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "core/polygon.h"

namespace fab::furniture {

struct NestItem {
    int id = 0;
    int demand = 1;
    std::vector<double> orientations;  // degrees
    Path shape;                        // counter-clockwise
};

struct NestInstance {
    std::string name;
    double strip_height = 0;
    std::vector<NestItem> items;
    double item_area() const;  // with demands
};

NestInstance parse_nest_instance(const Json& j, const std::string& file);
NestInstance read_nest_instance(const std::string& path);

struct NestPlacement {
    int item = 0;         // item id
    double rotation = 0;  // degrees, counter-clockwise about the origin, applied first
    Vec2 translation;
};

struct NestResult {
    double length = 0, density = 0;
    std::vector<NestPlacement> placements;
    double pixel = 0;  // raster scale used (instance units per pixel)
    long dockings = 0;
    double seconds = 0;
};

struct NestParams {
    double seconds = 60;     // time budget
    long max_dockings = -1;  // budget in dockings per chain (repeatable runs); -1: time only
    int rows = 0;            // raster rows across the strip; 0: chosen per instance
    double pixel = 0;  // raster scale in instance units (overrides rows); 0: chosen per instance
    std::uint64_t seed = 1;
    int chains = 2;  // independent searches run in parallel
    int criterion =
        0;  // docking ties: 0 E then right edge, 1 right edge then E, 2 right-field E only
    bool compact = true;    // final compaction: parts re-placed in holes further left
    int settle = 0;         // alternating left/down moves after each drop (fills concavities)
    int settle_chosen = 2;  // the same moves for the chosen drop only (cheap)
    // Annealing: a move lengthening the strip by a fraction d is taken with probability
    // exp(-d / T), T falling linearly to 0; 0: descent only.
    double temperature = 0.01;
    bool exact = true;  // finally slide the polygons themselves left/down (closes raster gaps)
    bool shuffle_odd_chains = true;  // odd chains start from a random order
    int reach = 8;  // > 0: moves take a part at most this many positions away in the order
    // Overlap minimisation on exact no-fit polygons after the raster docking (separator.h,
    // strip_search.h): the docking gets `raster_share` of the time, then `chains` searches
    // shrink the strip from its layout.
    bool overlap_search = true;
    // The chains compress the shortest layout their explorations found, each with its own
    // moves, rather than each its own (strip_search.h's phases, run as two parallel stages).
    bool share_best = true;
    double raster_share = 0.03;
    long max_moves = -1;  // budget in moved copies per search (repeatable runs; with
                          // max_dockings >= 0 and this < 0, no overlap search)
    double spacing = 0;   // least distance between parts (overlap search only)
};

// Called with (seconds elapsed, best density so far).
using NestProgress = std::function<void(double, double)>;

NestResult nest(const NestInstance& inst, const NestParams& params,
                const NestProgress& progress = {});

// The placed polygon of one placement.
Path placed_shape(const NestInstance& inst, const NestPlacement& p);

struct NestCheck {
    int overlapping_pairs = 0;  // pairs whose intersection area exceeds the tolerance
    int outside = 0;            // copies not inside [0, L] x [0, H]
    int bad_orientation = 0;
    int wrong_count = 0;  // items whose number of copies differs from the demand
    double max_overlap_area = 0;
    bool ok() const { return !overlapping_pairs && !outside && !bad_orientation && !wrong_count; }
};
// `spacing` > 0: parts closer than it count as overlapping.
NestCheck validate_nest(const NestInstance& inst, const NestResult& r, double area_tolerance = 1e-6,
                        double spacing = 0);

Json nest_to_json(const NestResult& r);
NestResult nest_from_json(const Json& j, const NestInstance& inst, const std::string& file);
std::string nest_svg(const NestInstance& inst, const NestResult& r);

}  // namespace fab::furniture
