// The whole of thesis 2.1 as one call: fit → simulate → analyse → orient → depth CSP → chassis →
// part geometry → meshes → verification. Each stage is its own header; this only chains them.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "core/mesh.h"
#include "mechanism/analysis.h"
#include "mechanism/chassis.h"
#include "mechanism/crankshaft.h"
#include "mechanism/depth_csp.h"
#include "mechanism/drive.h"
#include "mechanism/fit.h"
#include "mechanism/layout_graph.h"
#include "mechanism/part_geometry.h"
#include "mechanism/simulation.h"
#include "mechanism/verification.h"

namespace fab::mechanism {

// What the pipeline is doing, for a progress display: stage `index` of `total` (simulation,
// analysis, orientation, csp, chassis, geometry, verification) starts, with a detail line
// (e.g. "601 frames, periodic").
struct StageEvent {
    std::string stage;
    int index = 0, total = 7;
    std::string detail;  // about the stage just finished
};
using StageCallback = std::function<void(const StageEvent&)>;

struct PipelineParams {
    bool fit = true;
    FitParams fit_params;
    SimulationParams simulation;
    AnalysisParams analysis;
    CspParams csp;
    ChassisParams chassis;
    GeometryParams geometry;
    VerificationParams verification;
    bool verify = true;
    DriveParams drive;
    StageCallback progress;  // optional
};

struct PipelineResult {
    Scene scene;  // after fitting and anchoring
    double fit_scale = 1.0;
    Simulation simulation;
    Analysis analysis;
    LayoutGraph graph;
    DepthLayout depth;
    ChassisPlan chassis_plan;  // plates or crankshaft, and what holds each background axle
    ChassisResult chassis;
    std::vector<PartSolid> solids;
    std::vector<Mesh> meshes;  // per solid, placed as printed (world x, y at time 0; z from layout)
    std::vector<MeshCheck> checks;
    Verification verification;
    Json seconds = Json::object();
    std::vector<std::string> warnings;  // the reader's (things not printed) and the drive's
    bool watertight() const;
    std::string chassis_kind() const;  // "none", "plates" or "crankshaft"
};

// When no depth layout keeps the inclusions (thesis Fig. 2.6) or none is found in time, every part
// goes on a layer of its own (greedy_layering) and a warning says so; bad scenes throw InputError.
PipelineResult run_pipeline(Scene scene, const PipelineParams& params,
                            const std::string& file = "");

Json report_json(const PipelineResult& r);

}  // namespace fab::mechanism
