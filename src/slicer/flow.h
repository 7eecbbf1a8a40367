// Extrusion widths and cross-sections, PrusaSlicer's flow model: a bead of width w and height h
// is a rectangle with semicircular ends, area (w - h) h + pi h^2 / 4; neighbouring beads are
// placed at the spacing w - h (1 - pi/4) so they overlap by the rounded ends. Bridges are
// round threads of the nozzle diameter spaced by d + 0.05 mm.
#pragma once
#include "core/vec.h"
#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct Flow {
    double width = 0.45, height = 0.2;
    bool bridge = false;
    double spacing() const { return bridge ? width + 0.05 : width - height * (1 - kPi / 4); }
    double mm3_per_mm() const {
        return bridge ? kPi / 4 * width * width : (width - height) * height + kPi / 4 * height * height;
    }
};

// Width of a role on a layer, from the settings (0 = auto: 1.125 d, top infill and support d).
double extrusion_width(const PrintSettings& s, Role role, int extruder, bool first_layer,
                       double first_layer_height);
Flow role_flow(const PrintSettings& s, Role role, int extruder, const Layer& layer);
double first_layer_height(const PrintSettings& s);

// Filament length for an extruded volume (mm^3), with the extrusion multiplier.
inline double filament_per_mm3(const PrintSettings& s, int extruder) {
    double d = per_extruder(s.filament_diameter, extruder);
    return per_extruder(s.extrusion_multiplier, extruder) / (kPi / 4 * d * d);
}

}  // namespace fab::slicer
