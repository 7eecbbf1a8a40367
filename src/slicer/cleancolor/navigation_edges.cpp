// Thesis 1.4.4 "Navigation", the edges (both ways): nodes in neighbouring cells; pathway nodes
// N to their closest site G(d(n)); print paths' rungs to the nodes around them; the pathway
// nodes of one site on the same side of it (d(n)·d(m) > 0.5); the straight links.
#include <algorithm>
#include <cmath>

#include "slicer/cleancolor/navigation_build.h"
#include "slicer/cleancolor/straight_links.h"

namespace fab::cleancolor {

namespace {

using Edges = std::vector<std::pair<int, int>>;

void neighbour_edges(GraphBuild& b, Edges& edges) {
    const NavigationGraph& g = b.g;
    const int w = b.w, h = b.h, n_nodes = g.size();
    // The cell lists are loaded at random (print nodes go along strokes): the three rows of the
    // node kAhead further are fetched meanwhile.
    constexpr int kAhead = 8;
    const long cells = long(w) * h;
    for (int n = 0; n < n_nodes; ++n) {
        if (n + kAhead < n_nodes)
            for (long k : {long(g.cell[n + kAhead]) - w, long(g.cell[n + kAhead]),
                           long(g.cell[n + kAhead]) + w})
                if (k >= 0 && k < cells) __builtin_prefetch(b.bl.head.data() + k);
        const int ci = g.cell[n] % w, cj = g.cell[n] / w;
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
                int a = ci + di, c = cj + dj;
                if (!g.frame.inside(a, c)) continue;
                for (int m = b.bl.head[b.cell_of(a, c)]; m >= 0; m = b.bl.next[m])
                    if (m != n) edges.push_back({n, m});
            }
    }
}

// Pathway nodes near the print connect to it; of the farther ones (medial curves far from
// everything, e.g. between a small part and its ghost) one in 16 does, enough to link them.
// (site cell, node) of the linked nodes go to `groups`, grouped by sorting later (the nodes
// of a group in increasing order, as they were found).
void site_edges(GraphBuild& b, Edges& edges, Edges& groups) {
    const NavigationGraph& g = b.g;
    const int w = b.w;
    const double link_radius = 1.5 * b.radius_px + 2;
    auto in_N = [&](int n) {
        if (b.bl.rampart[n]) return true;
        if (n < b.sites_end) return false;
        return b.dist2(g.cell[n] % w, g.cell[n] / w) <= link_radius * link_radius ||
               (unsigned(g.cell[n]) * 2654435761u) >> 28 == 0;
    };
    groups.clear();
    for (int n = 0; n < g.size(); ++n) {
        if (!in_N(n)) continue;
        int s = b.site_cell(g.cell[n]);
        if (s < 0 || s == g.cell[n]) continue;
        for (int m = b.bl.head[s]; m >= 0; m = b.bl.next[m]) {
            edges.push_back({n, m});
            edges.push_back({m, n});
        }
        groups.push_back({s, n});
    }
}

// The closest node of another stroke in each quadrant within `window` cells of print node n
// (print nodes only unless any_kind; never ghosts).
void link_around(GraphBuild& b, int n, bool any_kind, int window, const std::vector<int>& span,
                 Edges& edges) {
    const NavigationGraph& g = b.g;
    const int w = b.w, h = b.h;
    const int ci = g.cell[n] % w, cj = g.cell[n] / w;
    int best[4] = {-1, -1, -1, -1};
    long best_d[4] = {1L << 40, 1L << 40, 1L << 40, 1L << 40};
    for (int dj = -window; dj <= window; ++dj) {  // rows, then columns: the scan order
        const int c = cj + dj;
        if (c < 0 || c >= h) continue;
        const int r = span[dj + window], lo = std::max(-r, -ci), hi = std::min(r, w - 1 - ci);
        const int* cells = b.bl.head.data() + size_t(c) * w + ci;
        for (int di = lo; di <= hi; ++di) {
            if (cells[di] < 0 || std::abs(di) + std::abs(dj) <= 2) continue;
            const long d2 = long(di) * di + long(dj) * dj;
            const int q = (di >= 0 ? 0 : 1) + (dj >= 0 ? 0 : 2);
            for (int m = cells[di]; m >= 0; m = b.bl.next[m])
                if (g.stroke[m] != g.stroke[n] && (any_kind || g.kind[m] == NodeKind::Print) &&
                    g.kind[m] != NodeKind::Ghost && d2 < best_d[q])
                    best_d[q] = d2, best[q] = m;
        }
    }
    for (int m : best)
        if (m >= 0) {
            edges.push_back({n, m});
            edges.push_back({m, n});
        }
}

// The fixed start of a rampart wall links to the closest pathway node of every kind around
// it (the channel is half the wall spacing away, beyond the rungs' reach).
void link_fixed(GraphBuild& b, int n, int radius, Edges& edges) {
    const NavigationGraph& g = b.g;
    const int w = b.w;
    const int ci = g.cell[n] % w, cj = g.cell[n] / w;
    int best[5] = {-1, -1, -1, -1, -1};
    long best_d[5] = {1L << 40, 1L << 40, 1L << 40, 1L << 40, 1L << 40};
    for (int dj = -radius; dj <= radius; ++dj)
        for (int di = -radius; di <= radius; ++di) {
            const int a = ci + di, c = cj + dj;
            if (!g.frame.inside(a, c)) continue;
            const long d2 = long(di) * di + long(dj) * dj;
            for (int m = b.bl.head[b.cell_of(a, c)]; m >= 0; m = b.bl.next[m]) {
                const int k = int(g.kind[m]);
                if (m != n && g.kind[m] != NodeKind::Ghost && d2 < best_d[k])
                    best_d[k] = d2, best[k] = m;
            }
        }
    for (int m : best)
        if (m >= 0) {
            edges.push_back({n, m});
            edges.push_back({m, n});
        }
}

// Open-path ends (infill) link to the closest nodes around them, and cyclic paths have
// rungs every millimetre to their neighbours, one per quadrant: no pathway runs in gaps
// narrower than two nozzle widths (nested perimeters) nor reaches small infill cells.
void print_links(GraphBuild& b, Edges& edges) {
    const NavigationGraph& g = b.g;
    const int window = int(std::ceil(2 * b.p.nozzle / b.res)) + 2;
    // The disc of the window as one span of columns per row (the largest |di| in it).
    std::vector<int> span(size_t(2 * window + 1));
    for (int dj = -window; dj <= window; ++dj) {
        int r = 0;
        while (long(r + 1) * (r + 1) + long(dj) * dj <= long(window) * window) ++r;
        span[dj + window] = r;
    }
    const int rung_every = std::max(1, int(std::lround(1.0 / b.res)));
    for (int s = 0; s < int(b.in.strokes.size()); ++s) {
        const std::vector<int>& nodes = g.stroke_nodes[s];
        if (b.in.strokes[s].role == Role::Rampart) {
            for (int n : nodes)
                link_fixed(b, n, int(std::ceil(b.p.fixed_link_radius / b.res)), edges);
            continue;
        }
        if (!b.in.strokes[s].closed) {
            for (int n : nodes) link_around(b, n, false, window, span, edges);
            continue;
        }
        for (size_t k = 0; k < nodes.size(); ++k)  // good seam corners get their own ways in
            if (k % rung_every == 0 || g.visibility[nodes[k]] < 0.5f)
                link_around(b, nodes[k], g.visibility[nodes[k]] < 0.5f, window, span, edges);
    }
    // Straight edges the pathways miss (straight_links.h).
    if (b.p.open_link_radius > 0) link_open_ends(g, b.in, b.p.open_link_radius, edges);
    if (b.p.loop_link_radius > 0)
        link_open_ends_to_loops(g, b.in, b.p.loop_link_radius, rung_every, edges);
}

struct Around {
    double angle;
    int node;
    Vec2 dir;  // unit vector from the site
};

// The pathway nodes of one site (cell s), sorted by angle around it, linked to the next ones
// (up to 6) on the same side of it.
void group_edges(GraphBuild& b, int s, const std::vector<int>& grp, std::vector<Around>& by_angle,
                 Edges& edges) {
    const NavigationGraph& g = b.g;
    const int w = b.w;
    const int si = s % w, sj = s / w;
    auto dir = [&](int n) {
        Vec2 v(g.cell[n] % w - si, g.cell[n] / w - sj);
        return v / std::max(1e-9, norm(v));
    };
    // Sorted by angle around the site, each angle and direction computed once (the same
    // comparisons, so the same order).
    by_angle.clear();
    for (int n : grp) {
        const Vec2 u = dir(n);
        by_angle.push_back({std::atan2(u.y, u.x), n, u});
    }
    std::sort(by_angle.begin(), by_angle.end(),
              [](const Around& a, const Around& c) { return a.angle < c.angle; });
    const int k = int(grp.size()), reach = std::min(k - 1, 6);
    for (int x = 0; x < k; ++x)
        for (int y = 1; y <= reach; ++y) {
            const Around &a = by_angle[x], &c = by_angle[(x + y) % k];
            if (a.node == c.node || (k <= reach + 1 && (x + y) >= k)) continue;
            if (dot(a.dir, c.dir) > 0.5) {
                edges.push_back({a.node, c.node});
                edges.push_back({c.node, a.node});
            }
        }
}

}  // namespace

void gather_edges(GraphBuild& b, Edges& edges) {
    neighbour_edges(b, edges);
    Edges& groups = b.sc.groups;
    site_edges(b, edges, groups);
    print_links(b, edges);
    std::sort(groups.begin(), groups.end());
    std::vector<int> grp;
    std::vector<Around> by_angle;
    for (size_t g0 = 0, g1 = 0; g0 < groups.size(); g0 = g1) {
        const int s = groups[g0].first;
        grp.clear();
        for (g1 = g0; g1 < groups.size() && groups[g1].first == s; ++g1)
            grp.push_back(groups[g1].second);
        if (grp.size() >= 2) group_edges(b, s, grp, by_angle, edges);
    }
}

// A loop must have a seam: only one worse than its best one costs (after the rungs: those go
// to the absolutely good corners).
void relative_seams(GraphBuild& b) {
    if (!b.p.seam_relative) return;
    for (int s = 0; s < int(b.in.strokes.size()); ++s) {
        const std::vector<int>& nodes = b.g.stroke_nodes[s];
        if (nodes.empty() || !b.in.strokes[s].closed || b.in.strokes[s].role == Role::Rampart)
            continue;
        float lo = 1;
        for (int n : nodes) lo = std::min(lo, b.g.visibility[n]);
        for (int n : nodes) b.g.visibility[n] -= lo;
    }
}

}  // namespace fab::cleancolor
