// Clean Color layer pictures: colour regions, prints by extruder, the rampart walls in red,
// planned travels (nozzle of the next extruder) in lime, refills bold black, and the seams
// (start of every cyclic part path) as white dots (thesis Fig. 1.6, 1.11).
#pragma once
#include <string>
#include <vector>

#include "core/bitmap.h"
#include "slicer/toolpath.h"

namespace fab::cleancolor {

Image render_clean_color_layer(const slicer::Layer& layer, const Bounds2& view, double pixels_per_mm = 10,
                               int max_size = 1600);
// DIR/layer_0000.png ... for the chosen layers (all when empty); returns the files.
std::vector<std::string> write_clean_color_previews(const std::vector<slicer::Layer>& layers,
                                                    const std::string& dir, const std::vector<int>& which);

}  // namespace fab::cleancolor
