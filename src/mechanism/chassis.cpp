#include "mechanism/chassis.h"

#include <algorithm>

#include "core/progress.h"

namespace fab::mechanism {

Paths strut_chassis(const std::vector<Vec2>& joints, const Paths& base, double width, double joint_radius) {
    // Nodes: the joints and the base's innermost point; a minimum spanning tree of bars.
    std::vector<Vec2> nodes = joints;
    if (!base.empty()) nodes.push_back(innermost_point(base));
    Paths out = base;
    for (Vec2 j : joints) out = unite(out, {circle(j, joint_radius, 48)});
    if (nodes.size() >= 2) {
        std::vector<char> in(nodes.size(), 0);
        in[0] = 1;
        for (size_t added = 1; added < nodes.size(); ++added) {
            double best = 1e300;
            size_t bi = 0, bj = 0;
            for (size_t i = 0; i < nodes.size(); ++i)
                if (in[i])
                    for (size_t j = 0; j < nodes.size(); ++j)
                        if (!in[j] && distance(nodes[i], nodes[j]) < best) best = distance(nodes[i], nodes[j]), bi = i, bj = j;
            in[bj] = 1;
            out = unite(out, offset_polylines({{nodes[bi], nodes[bj]}}, 0.5 * width, JoinType::Round, 0.05));
        }
    }
    return out;
}

ChassisResult synthesize_chassis(const Scene& scene, const Simulation& sim, const Analysis& an,
                                 const ChassisParams& params, const GeometryParams& geometry) {
    Stopwatch sw;
    ChassisResult out;
    if (an.chassis < 0) {
        out.method = "none";
        return out;
    }
    std::vector<Vec2> joints;
    Paths base;
    for (const Joint& j : scene.joints) {
        bool visible = !scene.parts[j.a].hidden && (j.b == kBackground || !scene.parts[j.b].hidden);
        if (visible && (j.a == kBackground || j.b == kBackground)) joints.push_back(j.anchor);
    }
    for (const Part& p : scene.parts)
        if (p.is_static && !p.hidden) base = unite(base, transformed(p.shape, p.pose));
    (void)sim;
    const double jr = 0.5 * geometry.axle_diameter + geometry.hinge_wall + 1.0;
    out.shape.outline = strut_chassis(joints, base, params.strut_width, jr);
    out.method = "struts";
    out.area_mm2 = area(out.shape.outline);
    out.seconds = sw.seconds();
    return out;
}

}  // namespace fab::mechanism
