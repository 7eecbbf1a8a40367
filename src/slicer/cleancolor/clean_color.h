// Clean Color (thesis chapter 1) on top of the slicer: azimuth optimisation, rampart, inclusion
// ordering, navigation with go-around/medial/rampart pathways, seams, refill, and the ooze
// metrics of the resulting G-code. Each stage has its own switch; `--clean-color` turns all on.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "slicer/cleancolor/azimuth.h"
#include "slicer/cleancolor/inclusion_tree.h"
#include "slicer/cleancolor/navigation_graph.h"
#include "slicer/cleancolor/ooze_analysis.h"
#include "slicer/cleancolor/rampart.h"
#include "slicer/cleancolor/refill.h"
#include "slicer/cleancolor/visibility.h"
#include "slicer/slice_pipeline.h"

namespace fab::cleancolor {

enum class OrderMode { Tree, Nearest, Best };

struct CleanColorParams {
    bool azimuth = false;
    AzimuthParams azimuth_params;
    bool rampart = false;
    RampartParams rampart_params;
    bool ordering = false;  // inclusion tree; off: the slicer's own ordering
    // One colour after the other on a layer: 1 always, 0 never, -1 (auto) with the tree order
    // only (the free order weighs the travel of each switch itself).
    int group_extruders = -1;
    // cc_ordering: tree = the thesis's fixed post-order (1.4.3); nearest = the same inclusion
    // constraint, each next path the one the navigation search reaches first (FreeOrder);
    // best = both searched on each layer's graph, the cheaper kept.
    OrderMode order_mode = OrderMode::Nearest;
    bool grouped() const {
        return group_extruders > 0 || (group_extruders < 0 && order_mode != OrderMode::Nearest);
    }
    InclusionParams inclusion;
    bool planner = false;       // navigation graph travels; off: straight travels
    NavigationParams nav;       // nav.seam: hidden (curvature) / occlusion (AO) / nearest
    double entry_slack_mm = 5;  // PlannerParams::entry_slack_mm
    bool refill = false;
    RefillParams refill_params;
    VisibilityParams visibility;
    bool any() const { return azimuth || rampart || ordering || planner || refill; }
    static CleanColorParams all_on();
};

struct CleanColorFigures {
    double azimuth_deg = 0;
    double interference_at_zero_mm3 = 0, interference_best_mm3 = 0;
    OozeReport ooze;                                              // of the written G-code
    std::vector<double> rampart_filament_mm, refill_filament_mm;  // per extruder
    long planner_nodes = 0, planner_edges = 0, planner_settled = 0;
    int planner_fallbacks = 0;
    int free_order_layers = 0;  // cc_ordering=best: layers where the nearest order was kept
    std::map<std::string, double> seconds;
};

// How many different extruders the model's volumes use (Clean Color needs two).
int colours_used(const Model& model);

// Slices `model` like slicer::slice, with the enabled Clean Color stages in between.
slicer::SliceResult slice_clean_color(const Model& model, const slicer::PrintSettings& s,
                                      const slicer::SliceOptions& o, const CleanColorParams& p,
                                      CleanColorFigures& figures);

// Colour regions of the slicer's layers (per extruder, `extruders` entries).
std::vector<ColorLayer> color_layers(const std::vector<slicer::Layer>& layers, int extruders);

// Extruder offsets of the settings for `extruders` tools (offsets[0] made 0: extruder 0's frame).
std::vector<Vec2> extruder_offsets(const slicer::PrintSettings& s, int extruders);

}  // namespace fab::cleancolor
