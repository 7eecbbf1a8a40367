// What "printable" means for a pipeline result, shared by the property tests (and mirrored in
// bench/mechanism_sweep_bench.cpp): 0 collisions, every part watertight, the chassis one solid
// piece (cavities inside it are no pieces), every background axle held.
#pragma once
#include <algorithm>
#include <map>
#include <numeric>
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

// Solid pieces: shells (triangles joined across edges used exactly twice, as MeshCheck::parts)
// that enclose material. A shell of negative volume bounds a cavity inside another shell (a
// static part fixed to the chassis and sealed in it leaves one around it) and is no piece.
inline int solid_pieces(const Mesh& m) {
    std::vector<int> parent(m.triangles.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::map<std::pair<int, int>, std::vector<int>> users;
    for (size_t t = 0; t < m.triangles.size(); ++t)
        for (int e = 0; e < 3; ++e) {
            const int a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
            users[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(t));
        }
    for (const auto& [edge, t] : users)
        if (t.size() == 2) parent[root(t[0])] = root(t[1]);
    std::map<int, double> volume;  // divergence theorem, per shell
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        const Vec3 a = m.vertices[m.triangles[t][0]], b = m.vertices[m.triangles[t][1]],
                   c = m.vertices[m.triangles[t][2]];
        volume[root(static_cast<int>(t))] +=
            (a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) +
             a.z * (b.x * c.y - b.y * c.x)) /
            6;
    }
    int pieces = 0;
    for (const auto& [shell, v] : volume) pieces += v > 0;
    return pieces;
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
        if (r.solids[k].part < 0 && solid_pieces(r.meshes[k]) != 1)
            return "chassis in " + std::to_string(solid_pieces(r.meshes[k])) + " pieces";
    }
    if (r.chassis_plan.unheld > 0) return std::to_string(r.chassis_plan.unheld) + " axles unheld";
    return "";
}

}  // namespace fab::mechanism
