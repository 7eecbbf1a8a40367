#include "mechanism/pipeline.h"

#include "core/error.h"
#include "core/progress.h"
#include "mechanism/layered_mesh.h"

namespace fab::mechanism {

bool PipelineResult::watertight() const {
    for (const MeshCheck& c : checks)
        if (!c.watertight()) return false;
    return true;
}

PipelineResult run_pipeline(Scene scene, const PipelineParams& params, const std::string& file) {
    PipelineResult r;
    Stopwatch total, sw;
    Progress progress("mechanism", 7);
    if (params.fit) r.fit_scale = fit_scene(scene, params.fit_params);
    anchor_static_parts(scene);
    r.scene = scene;
    r.simulation = simulate(r.scene, params.simulation);
    r.seconds["simulation"] = sw.seconds();
    progress.advance();
    sw.reset();
    r.analysis = analyse(r.scene, r.simulation, params.analysis);
    r.seconds["analysis"] = sw.seconds();
    progress.advance();
    sw.reset();
    r.graph = orient_graph(r.analysis);
    r.seconds["orientation"] = sw.seconds();
    progress.advance();
    sw.reset();
    r.depth = solve_depths(r.graph, r.analysis.names, params.csp);
    r.seconds["csp"] = sw.seconds();
    progress.advance();
    if (!r.depth.feasible) {
        std::string parts, rules;
        for (int v : r.depth.conflict) parts += (parts.empty() ? "" : ", ") + r.analysis.names[v];
        for (const std::string& s : r.depth.conflict_rules) rules += (rules.empty() ? "" : "; ") + s;
        if (r.depth.timed_out)
            throw InputError(file, "no depth layout found within the CSP time limit (raise --csp-seconds); "
                                   "the rules most likely in conflict involve parts " + parts + " (" + rules + ")");
        throw InputError(file, "no depth layout exists (thesis Fig. 2.6): parts " + parts +
                                   " cannot be layered or included (" + rules + ")");
    }
    sw.reset();
    r.chassis = synthesize_chassis(r.scene, r.simulation, r.analysis, params.chassis, params.geometry);
    r.seconds["chassis"] = sw.seconds();
    progress.advance();
    sw.reset();
    r.solids = build_parts(r.scene, r.simulation, r.analysis, r.graph, r.depth, r.chassis.shape, params.geometry);
    for (const PartSolid& s : r.solids) {
        Mesh m = layered_mesh(s.slabs);
        m.rotate_z(s.pose.angle, {0, 0, 0});
        m.translate({s.pose.position.x, s.pose.position.y, 0});
        r.checks.push_back(check_mesh(m));
        r.meshes.push_back(std::move(m));
    }
    r.seconds["geometry"] = sw.seconds();
    progress.advance();
    sw.reset();
    if (params.verify) r.verification = verify(r.solids, r.simulation, params.verification);
    r.seconds["verification"] = sw.seconds();
    progress.advance();
    r.seconds["total"] = total.seconds();
    return r;
}

Json report_json(const PipelineResult& r) {
    Json j;
    int parts = 0;
    for (const PartSolid& s : r.solids) parts += s.part >= 0;
    j["parts"] = parts;
    j["layers_total"] = r.depth.total;
    j["inclusions"] = r.graph.inclusions.size();
    j["layerings"] = r.graph.layerings.size();
    j["csp_optimal"] = r.depth.optimal;
    j["collisions"] = r.verification.collisions;
    j["chassis_area_mm2"] = r.chassis.area_mm2;
    j["chassis_method"] = r.chassis.method;
    if (!r.chassis.note.empty()) j["chassis_note"] = r.chassis.note;
    j["chassis_volume_fraction"] = r.chassis.volume_fraction;
    j["chassis_load_cases"] = r.chassis.load_cases;
    j["chassis_reduced_cases"] = r.chassis.reduced_cases;
    j["chassis_connected"] = r.chassis.connected;
    j["chassis_stages"] = r.chassis.stages;
    j["chassis_optimisation_seconds"] = r.chassis.optimisation_seconds;
    j["chassis_grid"] = r.chassis.grid;
    j["chassis_crankshaft"] = r.chassis.shape.crankshaft;
    j["chassis"] = r.analysis.chassis >= 0;
    j["watertight"] = r.watertight();
    j["frames"] = r.simulation.frames.size();
    j["periodic"] = r.simulation.periodic;
    j["fit_scale"] = r.fit_scale;
    j["restarts"] = r.graph.restarts;
    j["csp_seconds"] = r.depth.seconds;
    long triangles = 0;
    for (const Mesh& m : r.meshes) triangles += static_cast<long>(m.triangles.size());
    j["triangles"] = triangles;
    double height = 0;
    for (const PartSolid& s : r.solids)
        if (!s.slabs.empty()) height = std::max(height, s.slabs.back().z1);
    j["height_mm"] = height;
    j["seconds"] = r.seconds;
    return j;
}

}  // namespace fab::mechanism
