// Print azimuth optimisation (thesis 1.2). While extruder e prints, every idle extruder i
// travels over a ghost of e's region shifted by offsets[i] - offsets[e]; where that ghost lies
// over material of a colour other than i's, ooze of colour i smears the part. The interference
// volume I(Θ) = Σ_e Σ_{i≠e} |(R_Θ V_e + δ_i - δ_e) ∩ R_Θ (∪_{j≠i} V_j)| (for two extruders the
// thesis's I_L(Θ) + I_R(Θ)) is measured on layer images (dexels: pixel area × layer height) for Θ
// every `step_deg`, and the part is turned about Z by the best angle.
#pragma once
#include <vector>

#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

struct AzimuthParams {
    double step_deg = 10;     // thesis: 10° increments
    double resolution = 0.2;  // mm per pixel of the layer images
    int max_layers = 80;      // layers sampled (evenly, weighted); 0 = all
};

struct AzimuthResult {
    double best_deg = 0;
    double volume_at_zero = 0;  // mm³
    double volume_best = 0;     // mm³
    std::vector<double> angles_deg, volumes;
};

// Interference volume (mm³) of the layers turned by `theta_deg` about `center`.
double interference_volume(const std::vector<ColorLayer>& layers, const std::vector<Vec2>& offsets,
                           double theta_deg, const AzimuthParams& params = {});

AzimuthResult optimize_azimuth(const std::vector<ColorLayer>& layers,
                               const std::vector<Vec2>& offsets, const AzimuthParams& params = {});

// Turns regions and strokes of every layer by `theta_deg` about `center`.
void rotate_layers(std::vector<ColorLayer>& layers, double theta_deg, Vec2 center);
Vec2 layers_center(const std::vector<ColorLayer>& layers);

}  // namespace fab::cleancolor
