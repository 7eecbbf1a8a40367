// Thesis 1.4.3 "Ordering of perimeters": inclusion tree by flood fill, post-order traversal.
#include "slicer/cleancolor/inclusion_tree.h"

#include <algorithm>
#include <functional>

#include "core/bitmap.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

double stroke_length(const Stroke& s) {
    double len = 0;
    const Path& p = s.points;
    for (size_t k = 1; k < p.size(); ++k) len += distance(p[k - 1], p[k]);
    if (s.closed && p.size() > 2) len += distance(p.back(), p.front());
    return len;
}

namespace {

// One label per pixel: a path pixel carries its stroke index (>= 0), the rest is free (-1)
// until labelled by zone z as -2 - z (flood fill).
struct Labels {
    GridFrame frame;
    std::vector<int>& label;
    int zones = 0;
    int& at(int i, int j) { return label[size_t(j) * frame.width + i]; }
    int path(int i, int j) { return at(i, j) >= 0 ? at(i, j) : -1; }
    int zone(int i, int j) { return at(i, j) <= -2 ? -2 - at(i, j) : -1; }
    bool is_free(int i, int j) { return at(i, j) == -1; }
};

// Cyclic paths rasterised, then every 4-connected free zone labelled by a scanline span fill.
void label_zones(Labels& lb, const std::vector<Stroke>& strokes) {
    const int w = lb.frame.width, h = lb.frame.height;
    lb.label.assign(size_t(w) * h, -1);
    for (int s = 0; s < int(strokes.size()); ++s)
        if (strokes[s].closed)
            for_each_path_pixel(lb.frame, strokes[s].points, true, [&](int i, int j) {
                if (lb.frame.inside(i, j)) lb.at(i, j) = s;
            });
    std::vector<std::pair<int, int>> stack;
    for (int j0 = 0; j0 < h; ++j0)
        for (int i0 = 0; i0 < w; ++i0) {
            if (!lb.is_free(i0, j0)) continue;
            const int z = lb.zones++;
            stack.push_back({i0, j0});
            while (!stack.empty()) {
                auto [i, j] = stack.back();
                stack.pop_back();
                if (!lb.is_free(i, j)) continue;
                int l = i, r = i;
                while (l > 0 && lb.is_free(l - 1, j)) --l;
                while (r + 1 < w && lb.is_free(r + 1, j)) ++r;
                for (int k = l; k <= r; ++k) lb.at(k, j) = -2 - z;
                for (int c : {j - 1, j + 1}) {
                    if (c < 0 || c >= h) continue;
                    bool open = false;  // one seed per run of free pixels
                    for (int k = l; k <= r; ++k) {
                        const bool f = lb.is_free(k, c);
                        if (f && !open) stack.push_back({k, c});
                        open = f;
                    }
                }
            }
        }
}

// Adjacency of zone nodes [0, zones) and path nodes zones + stroke index. Links gathered as
// pairs (consecutive duplicates dropped), then sorted: adjacency lists in increasing order, as
// a set would give them, without a tree insertion per pixel.
std::vector<std::vector<int>> zone_graph(Labels& lb, int strokes) {
    const int zones = lb.zones;
    std::vector<std::pair<int, int>> links;
    auto link = [&](int a, int c) {
        if (a == c) return;
        if (!links.empty() && links.back() == std::pair<int, int>{a, c}) return;
        links.push_back({a, c});
    };
    for (int j = 0; j < lb.frame.height; ++j)
        for (int i = 0; i < lb.frame.width; ++i) {
            int p = lb.path(i, j);
            if (p < 0) continue;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    int a = i + di, c = j + dj;
                    if (!lb.frame.inside(a, c)) continue;
                    if (lb.path(a, c) >= 0)
                        link(zones + p, zones + lb.path(a, c));
                    else if (di == 0 || dj == 0)
                        link(zones + p, lb.zone(a, c));
                }
        }
    std::vector<std::vector<int>> adj(zones + strokes);
    for (auto [a, c] : links) adj[a].push_back(c), adj[c].push_back(a);
    for (std::vector<int>& v : adj) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
    }
    return adj;
}

// Open paths hang under the zone of their first point that is not on a cyclic path.
std::vector<std::vector<int>> open_paths_by_zone(Labels& lb, const std::vector<Stroke>& strokes) {
    std::vector<std::vector<int>> open_in_zone(lb.zones);
    for (int s = 0; s < int(strokes.size()); ++s) {
        if (strokes[s].closed) continue;
        int z = 0;
        for (Vec2 p : strokes[s].points) {
            int i = lb.frame.col(p.x), j = lb.frame.row(p.y);
            if (lb.frame.inside(i, j) && lb.zone(i, j) >= 0) {
                z = lb.zone(i, j);
                break;
            }
        }
        open_in_zone[z].push_back(s);
    }
    return open_in_zone;
}

// The tree, breadth-first from the zone touching the border (pixel (0,0) is in it: margin).
void grow_tree(InclusionTree& tree, Labels& lb, const std::vector<std::vector<int>>& adj,
               const std::vector<std::vector<int>>& open_in_zone) {
    const int zones = lb.zones;
    std::vector<int> node_of(adj.size(), -1);
    tree.nodes.push_back({true, -1, -1, {}});
    node_of[lb.zone(0, 0)] = 0;
    std::vector<int> queue{lb.zone(0, 0)};
    for (size_t q = 0; q < queue.size(); ++q) {
        const int g = queue[q], t = node_of[g];
        auto add_child = [&](int graph_node, bool is_zone, int stroke) {
            int id = int(tree.nodes.size());
            tree.nodes.push_back({is_zone, stroke, t, {}});
            tree.nodes[t].children.push_back(id);
            if (graph_node >= 0) {
                node_of[graph_node] = id;
                queue.push_back(graph_node);
            }
        };
        for (int m : adj[g])
            if (node_of[m] < 0) add_child(m, m < zones, m < zones ? -1 : m - zones);
        if (g < zones)
            for (int s : open_in_zone[g]) add_child(-1, false, s);
    }
}

// The open children chained nearest first from the longest one.
std::vector<int> chain_nearest(const InclusionTree& tree, const std::vector<Stroke>& strokes,
                               const std::vector<int>& open) {
    std::vector<int> chain;
    if (open.empty()) return chain;
    std::vector<char> used(open.size(), 0);
    chain.push_back(open[0]);
    used[0] = 1;
    Vec2 at = strokes[tree.nodes[open[0]].stroke].points.back();
    for (size_t step = 1; step < open.size(); ++step) {
        size_t best = 0;
        double best_d = 1e300;
        bool flip = false;
        for (size_t k = 0; k < open.size(); ++k) {
            if (used[k]) continue;
            const Path& q = strokes[tree.nodes[open[k]].stroke].points;
            double d0 = distance(at, q.front()), d1 = distance(at, q.back());
            if (std::min(d0, d1) < best_d) best_d = std::min(d0, d1), best = k, flip = d1 < d0;
        }
        used[best] = 1;
        chain.push_back(open[best]);
        const Path& q = strokes[tree.nodes[open[best]].stroke].points;
        at = flip ? q.front() : q.back();
    }
    return chain;
}

// Children by decreasing length (a zone counts the length of the paths it contains). The open
// paths (infill lines) of a zone form one child: their total length ranks it among the others
// (the thesis's F0, F1 are whole infills).
void order_children(InclusionTree& tree, const std::vector<Stroke>& strokes) {
    std::vector<double> weight(tree.nodes.size(), 0);
    for (int id = int(tree.nodes.size()) - 1; id >= 0; --id) {
        InclusionNode& nd = tree.nodes[id];
        if (!nd.zone)
            weight[id] = stroke_length(strokes[nd.stroke]);
        else
            for (int c : nd.children) weight[id] += weight[c];
    }
    for (InclusionNode& nd : tree.nodes) {
        std::vector<int> open, other;
        for (int c : nd.children)
            (!tree.nodes[c].zone && !strokes[tree.nodes[c].stroke].closed ? open : other)
                .push_back(c);
        std::stable_sort(other.begin(), other.end(),
                         [&](int a, int c) { return weight[a] > weight[c]; });
        std::stable_sort(open.begin(), open.end(),
                         [&](int a, int c) { return weight[a] > weight[c]; });
        const std::vector<int> chain = chain_nearest(tree, strokes, open);
        double open_weight = 0;
        for (int c : open) open_weight += weight[c];
        nd.children.clear();
        bool placed = chain.empty();
        for (int c : other) {
            if (!placed && open_weight >= weight[c]) {
                nd.children.insert(nd.children.end(), chain.begin(), chain.end());
                placed = true;
            }
            nd.children.push_back(c);
        }
        if (!placed) nd.children.insert(nd.children.end(), chain.begin(), chain.end());
    }
}

}  // namespace

InclusionTree inclusion_tree(const std::vector<Stroke>& strokes, const InclusionParams& params,
                             InclusionScratch* scratch) {
    InclusionTree tree;
    Bounds2 b;
    for (const Stroke& s : strokes) b.add(bounds(s.points));
    if (b.empty()) {
        tree.nodes.push_back({});
        return tree;
    }
    InclusionScratch own;
    Labels lb{GridFrame::covering(b, params.resolution, 3), (scratch ? *scratch : own).label};
    label_zones(lb, strokes);
    const std::vector<std::vector<int>> adj = zone_graph(lb, int(strokes.size()));
    grow_tree(tree, lb, adj, open_paths_by_zone(lb, strokes));
    order_children(tree, strokes);
    std::function<void(int)> visit = [&](int id) {
        for (int c : tree.nodes[id].children) visit(c);
        if (!tree.nodes[id].zone) tree.order.push_back(tree.nodes[id].stroke);
    };
    visit(0);
    return tree;
}

}  // namespace fab::cleancolor
