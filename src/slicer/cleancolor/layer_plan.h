// The planner on one layer (thesis 1.4.3 ordering, 1.4.4 navigation, 1.4.5 refill): the layer's
// print paths with the rampart walls first, in inclusion order (or a free order constrained by
// the inclusion tree), linked by planned travels, written back as the layer's paths.
#pragma once
#include <vector>

#include "core/bitmap.h"
#include "slicer/cleancolor/clean_color.h"
#include "slicer/cleancolor/travel_planner.h"

namespace fab::cleancolor {

// Everything plan_layer reads besides the layer; pointers may be null where a stage is off.
struct LayerPlanInput {
    int index = 0;
    const CleanColorParams* params = nullptr;
    const slicer::PrintSettings* settings = nullptr;
    const std::vector<Vec2>* offsets = nullptr;  // per extruder, offsets[0] = 0
    const std::vector<Stroke>* rampart_walls = nullptr;
    const Rampart* rampart = nullptr;             // null: no rampart
    const Bitmap* channel_mask = nullptr;         // the free channel between the walls
    const std::vector<Paths>* regions = nullptr;  // per extruder, this layer
    const std::vector<Paths>* regions_below = nullptr;
    const std::vector<Stroke>* strokes_below = nullptr;  // the layer below's beads as sliced
    const VisibilityGrid* ao = nullptr;                  // seam_position=occlusion
};

// A thread's buffers, reused from one layer to the next.
struct LayerScratch {
    NavigationScratch nav;
    InclusionScratch inclusion;
};

void plan_layer(slicer::Layer& layer, const LayerPlanInput& in, PlannerStats& stats,
                LayerScratch& scratch);

// The planner's view of a slicer path.
Stroke to_stroke(const slicer::ExtrusionPath& e);

}  // namespace fab::cleancolor
