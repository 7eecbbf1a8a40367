// Chassis synthesis (thesis 2.1.4): a 2D outline over the mechanism's bounding area, holding the
// background joints, anchored on the user's base region (static parts). With the topopt module:
// 2 mm grid, loads = background joint reactions of every frame (reduced exactly to a few
// right-hand sides, topopt/load_reduction.h), ABS (E = 2.3 GPa, ν = 0.35),
// area target from 10 % down until the structure disconnects (the last connected one is kept),
// 3×3 box smoothing, contour at 0.25. When 10 % cannot join the joints (joints far apart for
// their area), the target rises instead, to the first connected structure. The chassis sandwiches
// the mechanism as two plates, or is a crankshaft (see part_geometry.h).
#pragma once
#include <array>
#include <string>

#include "core/bitmap.h"
#include "mechanism/analysis.h"
#include "mechanism/part_geometry.h"

namespace fab::mechanism {

struct ChassisParams {
    double grid_mm = 2.0;
    double young_mpa = 2300.0;  // ABS
    double poisson = 0.35;
    double start_fraction = 0.10;
    double fraction_step = 0.02;
    int max_iterations = 30;  // per volume target
    double tolerance = 0.03;  // density change that ends a target's iterations
    double min_fraction = 0.02;
    double max_fraction = 0.40;  // when 10 % is disconnected, targets rise up to this
    double raise_step = 0.04;    // … in these steps
    int raise_patience = 2;      // … until this many steps in a row join no more joints
    int smoothing = 3;           // box filter size
    double iso = 0.25;
    double margin_mm = 8.0;    // around the mechanism's bounding box
    double strut_width = 6.0;  // fallback outline: bars between joints and base
    bool use_topopt = true;
    bool reduce_loads = true;  // false: all T load cases as right-hand sides (same result, slower)
};

struct ChassisResult {
    ChassisShape shape;
    std::string method;  // "topopt", "struts" or "none"
    double area_mm2 = 0;
    double volume_fraction = 0;
    int load_cases = 0;     // T: every simulated frame's background reactions
    int stages = 0;         // volume targets optimised
    int reduced_cases = 0;  // the exactly equivalent right-hand sides solved per iteration
    std::array<int, 2> grid{0, 0};
    double reduction_seconds = 0, optimisation_seconds = 0;
    double seconds = 0;
    bool connected = true;
    std::string note;
    Image picture;  // the kept densities (4 px per element), joints in red
};

ChassisResult synthesize_chassis(const Scene& scene, const Simulation& sim, const Analysis& an,
                                 const ChassisParams& params = {},
                                 const GeometryParams& geometry = {});

// The bars-and-disks outline used when topology optimisation is not available or fails.
Paths strut_chassis(const std::vector<Vec2>& joints, const Paths& base, double width,
                    double joint_radius);

}  // namespace fab::mechanism
