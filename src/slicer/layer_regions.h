// Multi-material layers: one region per extruder per layer from the slices of every volume.
// Where volumes of different extruders overlap, the later volume wins (as PrusaSlicer clips
// multipart objects) and the overlap is reported.
#pragma once
#include <vector>

#include "core/polygon.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct VolumeSlices {
    int extruder = 0;           // 0-based
    std::vector<Paths> layers;  // one region per layer
};

struct RegionsResult {
    std::vector<std::vector<LayerRegion>> layers;  // per layer, regions sorted by extruder
    double overlap_mm2 = 0;                        // summed area removed from earlier volumes
};

RegionsResult resolve_regions(const std::vector<VolumeSlices>& volumes, size_t layer_count);

}  // namespace fab::slicer
