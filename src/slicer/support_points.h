// Detection of support points (thesis 1.7.1, Algorithm 1, Dumas et al. 2014). Every segment
// endpoint of every print path (segments resampled to at most 5 mm) is tested against the
// layer directly below: a disk of the nozzle diameter is unsupported when more than 50 % of it
// lies outside the layer below (images at 0.05 mm per pixel). Points are then selected:
// along a perimeter, an unsupported point is kept unless a kept point of the same perimeter is
// within curvilinear distance tau; on other paths, unless a kept point at the same or lower z is
// within Euclidean distance tau (perimeters of all layers are processed before other paths).
#pragma once
#include <vector>

#include "core/vec.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct SupportPointParams {
    double nozzle_diameter = 0.4;    // disk diameter (mm)
    double unsupported_fraction = 0.5;  // more than this outside: unsupported
    double pixel = 0.05;             // image resolution (mm)
    double max_segment = 5.0;        // resampling threshold (mm)
    double tau = 2.0;                // cancelling distance (mm)
};

struct SupportPoints {
    std::vector<Vec3> points;  // in selection order (perimeters first)
    std::vector<int> per_layer;  // count per layer index
};

// `layers` in increasing z, with regions (the "layer below") and paths (without support).
SupportPoints detect_support_points(const std::vector<Layer>& layers,
                                    const SupportPointParams& p = {});

}  // namespace fab::slicer
