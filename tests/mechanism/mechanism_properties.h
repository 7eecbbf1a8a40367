// What "printable" means for a pipeline result, shared by the property tests (and mirrored in
// bench/mechanism_sweep_bench.cpp): 0 collisions, every part watertight, the chassis one solid
// piece (cavities inside it are no pieces), every background axle held.
#pragma once
#include <algorithm>
#include <string>

#include "mechanism/pipeline.h"

namespace fab::mechanism {

// Settings for many scenes in little time: a coarser chassis grid, fewer optimiser iterations,
// coarser sweeps (the verification still checks every frame and the poses between them at the
// default 2 mm step, so what is coarser can only show up as a collision, never hide one).
inline PipelineParams fast_pipeline_params() {
    PipelineParams p;
    p.csp.seconds = 5;
    p.chassis.grid_mm = 4.0;
    p.chassis.max_iterations = 12;
    p.simulation.max_time = 4;
    p.geometry.sweep_step = 1.0;      // carving sweeps (0.5); still dilated by the clearance
    p.analysis.max_step = 2.0;        // overlap tests (1.0)
    p.geometry.circle_segments = 24;  // pins, holes, bulges (48): 0.03 mm off a true circle
    return p;
}

// "" when printable, else what is wrong.
inline std::string printable_problem(const PipelineResult& r) {
    if (r.verification.collisions > 0) {
        const Collision& c = r.verification.examples.front();
        return "collisions " + std::to_string(r.verification.collisions) + " (" + c.a + " / " +
               c.b + " at frame " + std::to_string(c.frame) + ", " + std::to_string(c.area) +
               " mm2)";
    }
    for (size_t k = 0; k < r.checks.size(); ++k) {
        if (!r.checks[k].watertight()) return r.solids[k].name + " not watertight";
        if (r.solids[k].part < 0 && r.checks[k].pieces != 1)
            return "chassis in " + std::to_string(r.checks[k].pieces) + " pieces";
    }
    if (r.chassis_plan.unheld > 0) return std::to_string(r.chassis_plan.unheld) + " axles unheld";
    return "";
}

}  // namespace fab::mechanism
