// Chassis kind (thesis 2.1.4, 2.1.2.6): two plates sandwiching the mechanism, or a crankshaft —
// the chassis extruded over its whole depth interval and carved like a part, so that it reaches
// into the layers between the parts it hosts.
//
// Every background joint holds its part by an axle from the chassis. With plates the axle runs
// from the bottom (or top) plate through every layer up to the part, so it must not cross a layer
// where another part sweeps over it (a "coverer"). When neither column is free, the chassis must
// hold the axle from a layer next to the part — it is a crankshaft; when even those two layers are
// covered, nothing can hold the part, and the depth CSP is asked for a layout that frees one.
// The chassis is also a crankshaft when no axle column joins the two plates (they would print
// as separate pieces): extruded, it joins them wherever no part passes.
#pragma once
#include <string>
#include <vector>

#include "mechanism/analysis.h"
#include "mechanism/depth_csp.h"
#include "mechanism/part_geometry.h"

namespace fab::mechanism {

struct AxleHold {
    int joint = -1;  // scene joint index
    int node = -1;   // the part held by the chassis
    Vec2 anchor;
    std::vector<int> coverers;  // nodes whose sweep passes over the axle (world frame)
    enum class By { BottomPlate, TopPlate, Layer, Nothing } by = By::Nothing;
    int layer = -1;  // the chassis layer the axle starts from
};

// The coverers of every background joint's axle (independent of the layout).
std::vector<AxleHold> axle_coverers(const Scene& scene, const Simulation& sim, const Analysis& an,
                                    const GeometryParams& g = {});

struct ChassisPlan {
    bool crankshaft = false;
    std::vector<AxleHold> holds;  // with `by` and `layer` filled in
    int unheld = 0;               // holds with By::Nothing
    // Set by the pipeline from the built chassis: no axle column joined the plates (so it became
    // a crankshaft); axle fragments left loose by sweeps above and below, removed.
    bool plates_apart = false;
    int fragments = 0;
    double fragment_mm3 = 0;
};

ChassisPlan plan_chassis(std::vector<AxleHold> holds, const DepthLayout& depth, int chassis_node);

// The CSP rules asking that every axle in `holds` with By::Nothing be held by a chassis layer.
std::vector<AxleRule> axle_rules(const ChassisPlan& plan);

const char* hold_name(AxleHold::By by);

}  // namespace fab::mechanism
