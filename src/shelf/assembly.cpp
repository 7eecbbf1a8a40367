#include "shelf/assembly.h"

#include <algorithm>
#include <cmath>

#include "shelf/stability.h"

namespace fab::shelf {

Hardware shelf_hardware(const Shelf& s) {
    Hardware h;
    for (const Joint& j : s.joints) {
        if (j.kind == JointKind::Butt) {
            h.screws_4x50 += 2;
            continue;
        }
        if (j.kind == JointKind::Stand && j.lower < 0) {
            h.felt_pads += 2;
            continue;
        }
        h.screws_4x50 += 2;
        h.dowels_8x40 += 2;
    }
    StabilityReport st = check_stability(s);
    for (const ComponentStability& c : st.components) {
        double top = 0, lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
        for (int i : c.planks) top = std::max(top, plank_box(s.planks[i], s.plank).max.z);
        for (Vec2 p : c.support) {
            lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
            lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
        }
        double depth = c.support.empty() ? 0 : std::min(hi_x - lo_x, hi_y - lo_y);
        if (top > 4 * depth) ++h.wall_anchors;
    }
    return h;
}

std::vector<AssemblyStep> assembly_order(const Shelf& s) {
    const size_t n = s.planks.size();
    std::vector<std::vector<int>> below(n);  // what each plank is put onto
    for (const Joint& j : s.joints) {
        if (j.kind == JointKind::Stand) below[j.upper].push_back(j.lower);
        if (j.kind == JointKind::Rest) below[j.upper].push_back(j.lower);
    }
    std::vector<int> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = int(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return plank_box(s.planks[a], s.plank).min.z < plank_box(s.planks[b], s.plank).min.z;
    });
    std::vector<bool> placed(n, false);
    std::vector<AssemblyStep> steps;
    while (steps.size() < n) {
        bool progress = false;
        for (int i : order) {
            if (placed[i]) continue;
            bool ready = true;
            for (int b : below[i]) ready = ready && (b < 0 || placed[b]);
            if (!ready) continue;
            AssemblyStep st{i, below[i]};
            for (const Joint& j : s.joints)  // butt joints to planks already up
                if (j.kind == JointKind::Butt && j.upper == i && placed[j.lower])
                    st.onto.push_back(j.lower);
            steps.push_back(st);
            placed[i] = true;
            progress = true;
            break;
        }
        if (!progress)  // a cycle of rests (not made by the synthesis): the rest as they come
            for (int i : order)
                if (!placed[i]) steps.push_back({i, below[i]}), placed[i] = true;
    }
    return steps;
}

Json assembly_json(const Shelf& s) {
    Hardware h = shelf_hardware(s);
    Json steps = Json::array();
    for (const AssemblyStep& st : assembly_order(s))
        steps.push_back({{"plank", st.plank}, {"onto", st.onto}});
    return {{"hardware",
             {{"wood_screws_4x50", h.screws_4x50},
              {"dowels_8x40", h.dowels_8x40},
              {"felt_pads", h.felt_pads},
              {"wall_anchors", h.wall_anchors}}},
            {"order", steps}};
}

}  // namespace fab::shelf
