// From densities to a fabricable outline (thesis 2.1.4.2): 3x3 box smoothing, contour at the
// isovalue 0.25, and the check that supports and loads sit on one connected solid.
#include <algorithm>
#include <map>

#include "topopt/topopt.h"

namespace fab::topopt {

FloatGrid density_grid(const Problem& p, const std::vector<double>& densities) {
    GridFrame frame;
    frame.origin = p.origin;
    frame.pixel = p.h;
    frame.width = p.nelx;
    frame.height = p.nely;
    FloatGrid g(frame, 0.0f);
    for (int e = 0; e < p.elements() && e < int(densities.size()); ++e)
        g.data[e] = float(densities[e]);
    return g;
}

namespace {
FloatGrid prepared(const Problem& p, const std::vector<double>& densities,
                   const OutlineParams& params) {
    FloatGrid g = density_grid(p, densities);
    return params.smooth ? box_smooth(g) : g;
}
}  // namespace

Paths outline(const Problem& p, const std::vector<double>& densities, const OutlineParams& params) {
    // The domain is surrounded by void: contour the field padded with a ring of zeros (so the
    // level crosses between the last element centre and the void beyond, as inside the domain),
    // then keep the part inside the design domain.
    FloatGrid g = prepared(p, densities, params);
    GridFrame f = g.frame;
    f.origin = f.origin - Vec2{f.pixel, f.pixel};
    f.width += 2;
    f.height += 2;
    FloatGrid padded(f, 0.0f);
    for (int j = 0; j < g.height(); ++j)
        for (int i = 0; i < g.width(); ++i) padded.at(i + 1, j + 1) = g.at(i, j);
    Path domain = rectangle(p.origin, p.origin + Vec2{p.nelx * p.h, p.nely * p.h});
    return intersection(contour(padded, params.iso), {domain});
}

Connectivity check_group_connectivity(const Problem& p, const std::vector<double>& densities,
                                      const std::vector<std::vector<Vec2>>& groups,
                                      const OutlineParams& params) {
    FloatGrid g = prepared(p, densities, params);
    Bitmap solid(g.frame, 0);
    for (size_t k = 0; k < g.data.size(); ++k) solid.data[k] = g.data[k] >= params.iso ? 1 : 0;
    Components comp = connected_components(solid, true);
    Connectivity result;
    result.components = comp.count;
    // A point touches the solid elements around its nearest node (up to four); a group touches
    // what any of its points touches.
    std::vector<std::vector<int>> touching(groups.size());
    std::map<int, int> votes;
    for (size_t k = 0; k < groups.size(); ++k) {
        for (Vec2 q : groups[k]) {
            auto [i, j] = nearest_node(p, q);
            for (int dj = -1; dj <= 0; ++dj)
                for (int di = -1; di <= 0; ++di) {
                    int label = comp.labels.get(i + di, j + dj, 0);
                    auto& t = touching[k];
                    if (label > 0 && std::find(t.begin(), t.end(), label) == t.end())
                        t.push_back(label);
                }
        }
        for (int label : touching[k]) ++votes[label];
    }
    int main_label = 0, best = 0;
    for (auto [label, count] : votes)
        if (count > best) best = count, main_label = label;
    for (size_t k = 0; k < groups.size(); ++k)
        if (std::find(touching[k].begin(), touching[k].end(), main_label) == touching[k].end())
            result.missing.push_back(int(k));
    result.connected = main_label > 0 && result.missing.empty();
    return result;
}

Connectivity check_connectivity(const Problem& p, const std::vector<double>& densities,
                                const std::vector<Vec2>& points, const OutlineParams& params) {
    std::vector<std::vector<Vec2>> groups;
    for (Vec2 q : points) groups.push_back({q});
    return check_group_connectivity(p, densities, groups, params);
}

}  // namespace fab::topopt
