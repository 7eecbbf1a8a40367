// Rescaling a scene so its bounding box fits a square (thesis 2.1.5: 150 × 150 mm by default).
#pragma once
#include "mechanism/scene.h"

namespace fab::mechanism {

struct FitParams {
    double size_mm = 150.0;  // the side of the square the visible parts must fit
};

// Scales uniformly about the bounding box's corner, which moves to the origin. Returns the factor.
double fit_scene(Scene& scene, const FitParams& params = {});

}  // namespace fab::mechanism
