// The input of `fabsynth shelf`: boxes to hold, zones to keep clear, plank and stock sizes.
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "shelf/plank.h"

namespace fab::shelf {

struct Spec {
    std::vector<Item> items;
    std::vector<Zone> avoid;
    PlankStock plank;
    Stock stock;
    bool has_room = false;
    Box room;
    double wood_density = 0.5;  // g/cm^3
    double item_density = 0.5;  // g/cm^3 (kg per litre), for items without mass_kg
    Material material;          // its density is the wood_density unless that is given
};

// Parses and validates; every problem throws InputError(file, ...) naming the item or field:
// malformed boxes, overlapping items, an item in an avoid zone, an item no plank can hold.
Spec parse_spec(const Json& j, const std::string& file);
// The optional "plank" {thickness, width} and "stock" {length, kerf} objects of a spec or a
// shelf.json, over the defaults already in `plank` and `stock` (callers validate).
void read_plank_and_stock(const Json& j, const std::string& file, PlankStock& plank, Stock& stock);
Spec read_spec(const std::string& path);

// Mass of a box of `density` g/cm^3 (mm^3 -> kg).
inline double mass_from_volume(double volume_mm3, double density) {
    return volume_mm3 * density * 1e-6;
}

}  // namespace fab::shelf
