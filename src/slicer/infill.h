// Infill (thesis §2: "infills ... inside the shell ... dense or sparse"): surface classes found
// by comparing layers (top = not covered by the layer above, bottom/bridge = not resting on the
// layer below, solid shells = within top_solid_layers / bottom_solid_layers of such a surface),
// and line patterns clipped to each class: rectilinear, grid, triangles, stars, honeycomb
// (sparse) and rectilinear (solid, top, bridges over air along the best anchored direction).
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/flow.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct InfillParams {
    FillPattern pattern = FillPattern::Rectilinear;
    double density = 1.0;  // 0..1
    double angle_deg = 45;
    Flow flow;
    Role role = Role::SolidInfill;
    int extruder = 0;
    int layer_index = 0;  // rectilinear sparse/solid infill turns 90 degrees every layer
};

// Lines of the pattern clipped to `area` (open paths, unordered).
std::vector<ExtrusionPath> fill_area(const Paths& area, const InfillParams& p);

// The direction (degrees) in which bridge lines over `area` are best anchored on `below`.
double bridge_angle(const Paths& area, const Paths& below);

struct SurfaceClasses {
    Paths top, bridge, solid, sparse;
};
// Splits a fill area: `top_surface` = slice not covered above, `bottom_surface` = not resting
// on the layer below (empty on the first layer, where everything under the shells is solid),
// `shell` = the union of top/bottom surfaces within the solid layer counts.
SurfaceClasses classify_fill(const Paths& fill, const Paths& top_surface,
                             const Paths& bottom_surface, const Paths& shell, double density,
                             double solid_below_area, bool first_layer);

}  // namespace fab::slicer
