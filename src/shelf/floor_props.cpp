#include "shelf/floor_props.h"

#include <algorithm>

#include "shelf/snapping.h"

namespace fab::shelf {
namespace {

// The highest horizontal below `top` (by min_vertical 20 at least) that holds the whole foot of
// v, or -1 (the floor).
int base_under(const Shelf& s, int h, const Box& foot, double top) {
    int base = -1;
    double bottom = 0;
    for (size_t q = 0; q < s.planks.size(); ++q) {
        const Plank& o = s.planks[q];
        if (int(q) == h || !o.horizontal()) continue;
        const Box ob = plank_box(o, s.plank);
        if (ob.max.z > top - 20 || ob.max.z <= bottom) continue;
        bool holds = true;
        for (int k = 0; k < 2; ++k)
            holds = holds && ob.min[k] <= foot.min[k] + 1e-6 && ob.max[k] >= foot.max[k] - 1e-6;
        if (holds) bottom = ob.max.z, base = int(q);
    }
    return base;
}

// A vertical under horizontal h with its low side at x along h's length axis, down to the floor
// or onto the plank `base` below, when that column is clear of items, zones, other planks and
// the room's walls.
bool prop_column(const Shelf& s, int h, double x, Plank& v, int& base) {
    const Plank& p = s.planks[size_t(h)];
    const double T = s.plank.thickness, top = p.center.z - T / 2;
    v = Plank{};
    v.orientation = Orientation::Vertical;
    v.width_axis = p.width_axis;
    v.center = p.center;
    v.center[p.length_axis()] = x + T / 2;
    v.length = 1;
    base = base_under(s, h, plank_box(v, s.plank), top);
    const double bottom = base < 0 ? 0 : s.planks[size_t(base)].center.z + T / 2;
    v.length = top - bottom;
    v.center.z = (top + bottom) / 2;
    if (v.length < 20 || v.length > s.stock.length) return false;
    const Box b = plank_box(v, s.plank);
    return clear_of_all(s, b, h, base);
}

// The weakest group's margin (both load cases) and its index.
double weakest(const StabilityReport& r, size_t& group) {
    double m = 1e300;
    for (size_t g = 0; g < r.components.size(); ++g) {
        const ComponentStability& c = r.components[g];
        double cm = std::min(c.margin_loaded, c.margin_unloaded);
        if (cm < m) m = cm, group = g;
    }
    return m;
}

// How far the groups fall short of the margin, summed (0: the shelf stands). A sum, not the
// weakest alone: two groups equally short must each be able to gain from a prop.
double shortfall(const StabilityReport& r, const StabilityParams& p) {
    double d = 0;
    for (const ComponentStability& c : r.components)
        d += std::max(0.0, p.min_margin - std::min(c.margin_loaded, c.margin_unloaded));
    return d;
}

void add_prop(Shelf& s, int h, Plank v, int base) {
    const Plank& p = s.planks[size_t(h)];
    const int a = p.length_axis(), id = int(s.planks.size());
    v.id = id;
    s.planks.push_back(v);
    Joint rest{JointKind::Rest, h, id, -1};
    rest.overhang = v.center[a] - s.plank.thickness / 2 - (p.center[a] - p.length / 2);
    s.joints.push_back(rest);
    s.joints.push_back({JointKind::Stand, id, base, 0});
}

void remove_last_prop(Shelf& s) {
    s.planks.pop_back();
    s.joints.resize(s.joints.size() - 2);
}

// The clear column under the group's horizontals that lowers the shelf's shortfall most, added
// (false: none lowers it).
bool add_best_prop(Shelf& s, const std::vector<int>& group, double before, const StabilityParams& p,
                   double step, long budget, long& spent) {
    const long check = long(s.planks.size() + s.joints.size()) / 40;
    double best = before - 1e-6, best_x = 0;
    int best_h = -1;
    for (int h : group) {
        if (!s.planks[size_t(h)].horizontal()) continue;
        const double T = s.plank.thickness, len = s.planks[size_t(h)].length;
        const double lo = s.planks[size_t(h)].center[s.planks[size_t(h)].length_axis()] - len / 2;
        for (double off = 0; off < len - T + step && spent < budget; off += step) {
            const double x = lo + std::min(off, len - T);
            Plank v;
            int base = -1;
            ++spent;
            if (!prop_column(s, h, x, v, base)) continue;
            spent += check;
            add_prop(s, h, v, base);
            const double d = shortfall(check_stability(s, p), p);
            remove_last_prop(s);
            if (d < best) best = d, best_h = h, best_x = x;
        }
    }
    if (best_h < 0) return false;
    Plank v;
    int base = -1;
    prop_column(s, best_h, best_x, v, base);
    add_prop(s, best_h, v, base);
    return true;
}

}  // namespace

int prop_weak_groups(Shelf& s, const StabilityParams& p, long budget, long* spent, int max_props,
                     double step) {
    int added = 0;
    long work = 0;
    for (; added < max_props && work < budget; ++added) {
        work += long(s.planks.size() + s.joints.size()) / 40;
        StabilityReport r = check_stability(s, p);
        if (r.stable) break;
        size_t g = 0;
        weakest(r, g);
        const double before = shortfall(r, p);
        if (!add_best_prop(s, r.components[g].planks, before, p, step, budget, work)) break;
    }
    if (spent) *spent += work;
    return added;
}

}  // namespace fab::shelf
