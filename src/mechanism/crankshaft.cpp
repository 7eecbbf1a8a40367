#include "mechanism/crankshaft.h"

#include "mechanism/sweep.h"

namespace fab::mechanism {

std::vector<AxleHold> axle_coverers(const Scene& scene, const Simulation& sim, const Analysis& an,
                                    const GeometryParams& g) {
    std::vector<AxleHold> out;
    if (an.chassis < 0) return out;
    // The axle with its clearance and the wall the chassis keeps around it.
    const double r = 0.5 * g.axle_diameter + g.clearance + g.hinge_wall;
    for (size_t k = 0; k < scene.joints.size(); ++k) {
        const Joint& j = scene.joints[k];
        if (j.a != kBackground && j.b != kBackground) continue;
        const int part = j.a == kBackground ? j.b : j.a;
        const int node = an.node_of_part(part);
        if (node < 0) continue;
        AxleHold h;
        h.joint = static_cast<int>(k);
        h.node = node;
        h.anchor = j.anchor;
        const Paths axle{circle(j.anchor, r, 32)};
        for (int v = 0; v < an.nodes(); ++v) {
            const int pv = an.part_of_node[v];
            if (v == node || v == an.chassis || pv < 0) continue;
            const Paths& shape = scene.parts[pv].shape;
            auto poses =
                densify(relative_track(sim, kBackground, pv), shape_radius(shape), g.sweep_step);
            if (sweep_overlaps(axle, shape, poses, 1e-3)) h.coverers.push_back(v);
        }
        out.push_back(std::move(h));
    }
    return out;
}

ChassisPlan plan_chassis(std::vector<AxleHold> holds, const DepthLayout& depth, int chassis_node) {
    ChassisPlan plan;
    if (chassis_node < 0 || !depth.feasible) return plan;
    const int lc = depth.l[chassis_node], hc = depth.h[chassis_node];
    for (AxleHold& h : holds) {
        auto occupied = [&](int layer) {
            for (int v : h.coverers)
                if (depth.l[v] <= layer && layer <= depth.h[v]) return true;
            return false;
        };
        auto free_between = [&](int a, int b) {
            for (int k = a; k <= b; ++k)
                if (occupied(k)) return false;
            return true;
        };
        const int l = depth.l[h.node], hi = depth.h[h.node];
        if (free_between(lc + 1, l - 1)) {
            h.by = AxleHold::By::BottomPlate, h.layer = lc;
        } else if (free_between(hi + 1, hc - 1)) {
            h.by = AxleHold::By::TopPlate, h.layer = hc;
        } else if (!occupied(l - 1)) {
            h.by = AxleHold::By::Layer, h.layer = l - 1;
        } else if (!occupied(hi + 1)) {
            h.by = AxleHold::By::Layer, h.layer = hi + 1;
        } else {
            h.by = AxleHold::By::Nothing;
        }
        plan.crankshaft |= h.by == AxleHold::By::Layer;
        plan.unheld += h.by == AxleHold::By::Nothing;
    }
    plan.holds = std::move(holds);
    return plan;
}

std::vector<AxleRule> axle_rules(const ChassisPlan& plan) {
    std::vector<AxleRule> out;
    for (const AxleHold& h : plan.holds)
        if (h.by == AxleHold::By::Nothing && !h.coverers.empty())
            out.push_back({h.node, h.coverers});
    return out;
}

const char* hold_name(AxleHold::By by) {
    switch (by) {
        case AxleHold::By::BottomPlate:
            return "bottom plate";
        case AxleHold::By::TopPlate:
            return "top plate";
        case AxleHold::By::Layer:
            return "chassis layer";
        case AxleHold::By::Nothing:
            return "nothing";
    }
    return "?";
}

}  // namespace fab::mechanism
