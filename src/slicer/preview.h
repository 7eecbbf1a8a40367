// Layer pictures: every path drawn at its extrusion width, coloured by role (PrusaSlicer's
// palette) and tinted per extruder, travels as thin grey lines between consecutive paths.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/bitmap.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct PreviewParams {
    double pixels_per_mm = 10;
    int max_size = 1600;  // pixels, the longer side
    bool travels = true;
};

// The picture of one layer framed on `view` (mm).
Image render_layer(const Layer& layer, const Bounds2& view, const PreviewParams& p = {});
Rgb role_color(Role r, int extruder);

// Writes DIR/layer_0000.png ... for the chosen layer indices (all when empty).
std::vector<std::string> write_previews(const std::vector<Layer>& layers, const std::string& dir,
                                        const std::vector<int>& which, const PreviewParams& p = {});

// The shared frame of write_previews: every picture framed on one view (all paths' bounds plus
// 2 mm; travel paths left out of the bounds unless view_includes_travel), rendered in parallel.
using LayerRenderer = std::function<Image(const Layer&, const Bounds2& view)>;
std::vector<std::string> write_layer_pngs(const std::vector<Layer>& layers, const std::string& dir,
                                          const std::vector<int>& which, bool view_includes_travel,
                                          const LayerRenderer& render);

}  // namespace fab::slicer
