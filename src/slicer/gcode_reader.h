// G-code read back (ours or PrusaSlicer's) grouped into layers: extrusion segments per layer
// with their ;TYPE:, tool and filament, plus the checks the tests and the PrusaSlicer comparison
// need (Z never decreasing between layers, moves inside the bed, tools used) and the region
// enclosed by the external perimeters of a layer, rasterised for intersection-over-union.
#pragma once
#include <string>
#include <vector>

#include "core/bitmap.h"
#include "core/polygon.h"
#include "slicer/gcode_program.h"

namespace fab::slicer {

struct GcodeLayer {
    double z = 0;
    std::vector<GcodeSegment> extrusions;  // the extruding moves at this Z
    std::vector<Path> external_loops;      // consecutive External perimeter moves, one per loop
    std::vector<char> overhang_only;  // per loop: typed "Overhang perimeter" only (PrusaSlicer)
};

struct GcodeInfo {
    std::vector<GcodeLayer> layers;   // in file order, one per distinct print Z with extrusion
    std::vector<double> filament_mm;  // net E per tool
    Bounds2 xy;                // every XY position the head visits (after G28 homing: x,y known)
    bool z_increasing = true;  // the Z of successive extruding layers never decreases
    long moves = 0;
};

GcodeInfo summarize_gcode(const GcodeProgram& program);

// Region enclosed by the external perimeter loops of a layer (even-odd), at `pixel` mm.
Bitmap external_region(const GcodeLayer& layer, const GridFrame& frame);

struct LayerIoU {
    double z;
    double iou;
    double union_mm2 = 0;  // area of the union of both regions
    // mean distance between the two boundaries: area of the symmetric difference over the mean
    // length of the two boundaries (mm); tells a real difference from rasterisation on regions
    // of a few pixels
    double deviation_mm = 0;
};
// Per-layer IoU of the external-perimeter regions of two G-codes, layers matched by Z (0.01 mm);
// a layer present in one file only scores 0.
std::vector<LayerIoU> compare_external_regions(const GcodeInfo& a, const GcodeInfo& b,
                                               double pixel = 0.1);

}  // namespace fab::slicer
