#include "shelf/stability.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fab::shelf {

std::vector<int> connected_groups(const Shelf& s, int* count) {
    std::vector<int> parent(s.planks.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    for (const Joint& j : s.joints)
        if (j.upper >= 0 && j.lower >= 0) parent[find(j.upper)] = find(j.lower);
    std::vector<int> label(s.planks.size(), -1), root_label(s.planks.size(), -1);
    int n = 0;
    for (size_t i = 0; i < s.planks.size(); ++i) {
        int r = find(int(i));
        if (root_label[r] < 0) root_label[r] = n++;
        label[i] = root_label[r];
    }
    if (count) *count = n;
    return label;
}

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
    std::sort(pts.begin(), pts.end(),
              [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    std::vector<Vec2> h(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
        h[k++] = pts[i - 1];
    }
    h.resize(k - 1);
    return h;
}

double signed_margin(const std::vector<Vec2>& hull, Vec2 q) {
    if (hull.size() < 3) return -1e9;
    double m = 1e300;
    for (size_t i = 0; i < hull.size(); ++i) {
        Vec2 a = hull[i], b = hull[(i + 1) % hull.size()];
        double len = distance(a, b);
        if (len <= 0) continue;
        m = std::min(m, cross(b - a, q - a) / len);
    }
    return m;
}

StabilityReport check_stability(const Shelf& s, const StabilityParams& p) {
    int n = 0;
    std::vector<int> group = connected_groups(s, &n);
    StabilityReport r;
    r.components.resize(n);
    std::vector<double> wood_mass(n, 0), item_mass(n, 0);
    std::vector<Vec2> wood_moment(n), item_moment(n);
    std::vector<std::vector<Vec2>> contacts(n);
    for (size_t i = 0; i < s.planks.size(); ++i) {
        int g = group[i];
        r.components[g].planks.push_back(int(i));
        Box b = plank_box(s.planks[i], s.plank);
        double m = b.volume() * s.wood_density * 1e-6;
        wood_mass[g] += m;
        wood_moment[g] += Vec2{b.center().x, b.center().y} * m;
        if (b.min.z <= 1e-6) {
            contacts[g].push_back({b.min.x, b.min.y});
            contacts[g].push_back({b.max.x, b.min.y});
            contacts[g].push_back({b.max.x, b.max.y});
            contacts[g].push_back({b.min.x, b.max.y});
        }
    }
    for (size_t k = 0; k < s.items.size(); ++k) {
        int pl = k < s.item_plank.size() ? s.item_plank[k] : -1;
        if (pl < 0) continue;
        int g = group[pl];
        Vec3 c = s.items[k].box.center();
        item_mass[g] += s.items[k].mass_kg;
        item_moment[g] += Vec2{c.x, c.y} * s.items[k].mass_kg;
    }
    r.stable = n > 0;
    r.margin = 1e300;
    for (int g = 0; g < n; ++g) {
        ComponentStability& c = r.components[g];
        c.grounded = !contacts[g].empty();
        c.support = convex_hull(contacts[g]);
        c.com_unloaded = wood_moment[g] / std::max(wood_mass[g], 1e-12);
        c.com_loaded =
            (wood_moment[g] + item_moment[g]) / std::max(wood_mass[g] + item_mass[g], 1e-12);
        c.margin_loaded = c.grounded ? signed_margin(c.support, c.com_loaded) : -1e9;
        c.margin_unloaded = c.grounded ? signed_margin(c.support, c.com_unloaded) : -1e9;
        double m = std::min(c.margin_loaded, c.margin_unloaded);
        r.margin = std::min(r.margin, m);
        if (m < p.min_margin) r.stable = false;
    }
    if (n == 0) r.margin = 0;
    return r;
}

}  // namespace fab::shelf
