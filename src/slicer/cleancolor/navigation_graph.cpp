// Thesis 1.4.4 "Navigation": the navigation graph (nodes, pathways, edges, edge costs).
#include "slicer/cleancolor/navigation_graph.h"

#include <algorithm>
#include <cmath>

#include "slicer/cleancolor/feature_transform.h"
#include "slicer/cleancolor/pathway_scan.h"
#include "slicer/cleancolor/printed_penalty.h"
#include "slicer/cleancolor/raster_util.h"
#include "slicer/cleancolor/straight_links.h"

namespace fab::cleancolor {

namespace {

struct Builder {
    NavigationGraph& g;
    std::vector<int>& head;  // first node per cell (linked lists through next)
    std::vector<int> next;
    std::vector<char> rampart;

    int add(int cell, int stroke, NodeKind kind) {
        for (int n = head[cell]; n >= 0; n = next[n])
            if (g.stroke[n] == stroke) return n;  // one node per stroke (or -1) per cell
        int id = g.size();
        g.cell.push_back(cell);
        g.stroke.push_back(stroke);
        g.kind.push_back(kind);
        g.visibility.push_back(0);
        rampart.push_back(0);
        next.push_back(head[cell]);
        head[cell] = id;
        return id;
    }
};

// Colours present per world pixel (bit e: colour e in this slice, bit 4 + e: in the one below),
// the slice image of 1.4.1.
// Written into `img`, `tmp` holding one colour at a time (both reused between layers).
void colour_image(const std::vector<Paths>& regions, const std::vector<Paths>& below,
                  const GridFrame& lattice, Bitmap& img, Bitmap& tmp) {
    Bounds2 b;
    for (const Paths& r : regions) b.add(bounds(r));
    for (const Paths& r : below) b.add(bounds(r));
    // Covering b, its pixels on the lattice's (whole-pixel shifts from the carriage grid).
    const GridFrame f = frame_on_lattice(b, lattice);
    img.frame = tmp.frame = f;
    img.data.assign(size_t(f.width) * f.height, 0);
    auto add = [&](const std::vector<Paths>& set, int shift) {
        for (int e = 0; e < int(set.size()) && e < 4; ++e) {
            if (set[e].empty()) continue;
            tmp.data.assign(img.data.size(), 0);
            rasterize_into(tmp, set[e]);
            const std::uint8_t bit = std::uint8_t(1u << (e + shift));
            for (size_t k = 0; k < tmp.data.size(); ++k)
                if (tmp.data[k]) img.data[k] |= bit;
        }
    };
    add(regions, 0);
    add(below, 4);
}

// Rampart circulation pathways in every extruder's frame.
void add_rampart_pathways(Builder& bl, const GridFrame& f, const Paths& channel,
                          const std::vector<Vec2>& off) {
    for (const Path& ring : channel)
        for (const Vec2& o : off)
            for_each_path_pixel(f, translate(Paths{ring}, o * -1.0)[0], true, [&](int a, int c) {
                if (!f.inside(a, c)) return;
                int n = bl.add(c * f.width + a, -1, NodeKind::Rampart);
                bl.rampart[n] = 1;
            });
}

// The graph's CSR from the gathered edges. They come with repeats (the same pair from several
// rules): one of each, in increasing target order, costed once by edge_cost(from, to) ->
// (cost, later kind).
template <class EdgeCost>
void build_csr(NavigationGraph& g, const std::vector<std::pair<int, int>>& edges, int n_nodes,
               EdgeCost&& edge_cost) {
    g.first.assign(n_nodes + 1, 0);
    for (const auto& e : edges) ++g.first[e.first + 1];
    for (int n = 0; n < n_nodes; ++n) g.first[n + 1] += g.first[n];
    g.target.resize(edges.size());
    g.cost.resize(edges.size());
    if (!g.later.empty()) g.edge_later.resize(edges.size());
    std::vector<int> fill(g.first.begin(), g.first.end() - 1);
    for (const auto& e : edges) g.target[fill[e.first]++] = e.second;
    int kept = 0;
    for (int n = 0; n < n_nodes; ++n) {
        const int b0 = g.first[n], b1 = g.first[n + 1];
        std::sort(g.target.begin() + b0, g.target.begin() + b1);
        g.first[n] = kept;
        for (int k = b0; k < b1; ++k)
            if (k == b0 || g.target[k] != g.target[k - 1]) {
                g.target[kept] = g.target[k];
                const auto [cost, later_kind] = edge_cost(n, g.target[k]);
                g.cost[kept] = cost;
                if (!g.later.empty()) g.edge_later[kept] = later_kind;
                ++kept;
            }
    }
    g.first[n_nodes] = kept;
    g.target.resize(kept);
    g.cost.resize(kept);
    if (!g.later.empty()) g.edge_later.resize(kept);
}

}  // namespace

NavigationGraph navigation_graph(const NavigationInput& in, const NavigationParams& p,
                                 NavigationScratch* scratch) {
    NavigationGraph g;
    NavigationScratch own;
    NavigationScratch& sc = scratch ? *scratch : own;
    const double res = p.resolution;
    std::vector<Vec2> off = in.offsets;
    if (off.empty()) off.push_back({0, 0});
    const int ne = int(off.size());
    auto ext = [&](const Stroke& s) { return std::clamp(s.extruder, 0, ne - 1); };

    Bounds2 b, world;
    for (const Stroke& s : in.strokes)
        for (Vec2 q : s.points) {
            world.add(q);
            for (int i = 0; i < ne; ++i)
                if (i == ext(s) || s.closed) b.add(q - off[i]);
        }
    for (const Path& ring : in.channel)
        for (Vec2 q : ring)
            for (int i = 0; i < ne; ++i) b.add(q - off[i]);
    for (const Paths& r : in.regions) world.add(bounds(r));
    if (b.empty()) return g;
    const double radius_px = p.go_around * p.nozzle / res;
    g.frame = GridFrame::covering(b, res, int(std::ceil(radius_px)) + 4);
    const GridFrame& f = g.frame;
    const int w = f.width, h = f.height;
    g.stroke_nodes.resize(in.strokes.size());

    if (sc.head.size() < size_t(w) * h) sc.head.resize(size_t(w) * h, -1);
    Builder bl{g, sc.head, {}, {}};
    auto cell_of = [&](int i, int j) { return j * w + i; };

    // Print nodes (carriage cells while printing) and ghost nodes (other extruders' frames).
    for (int s = 0; s < int(in.strokes.size()); ++s) {
        const Stroke& st = in.strokes[s];
        if (st.points.empty()) continue;
        const int e = ext(st);
        const bool seams = st.closed && st.role != Role::Rampart && p.seam == SeamMode::Hidden;
        std::vector<double> vis;
        if (seams)
            vis = seam_costs(st.points, material_on_left(st.points, in.regions[e]), p.seam_params);
        auto add_print = [&](Vec2 q, double v) {
            int i = f.col(q.x - off[e].x), j = f.row(q.y - off[e].y);
            if (!f.inside(i, j)) return;
            const int before = g.size();
            int n = bl.add(cell_of(i, j), s, NodeKind::Print);
            // A node of stroke s was made here (bl.add returns its own stroke's node), so a node
            // not fresh is in stroke_nodes[s] already.
            const bool fresh = n >= before;
            if (fresh) g.stroke_nodes[s].push_back(n);
            if (p.seam == SeamMode::Occlusion && in.ao && st.closed && st.role != Role::Rampart)
                v = in.ao(q);
            g.visibility[n] = fresh ? float(v) : std::min(g.visibility[n], float(v));
        };
        if (st.role == Role::Rampart) {  // fixed start: a ring's first point, an arc's ends
            add_print(st.points.front(), 0);
            if (!st.closed) add_print(st.points.back(), 0);
            continue;
        }
        if (!st.closed) {
            add_print(st.points.front(), 0);
            add_print(st.points.back(), 0);
            continue;
        }
        const size_t n = st.points.size();
        // Seam costs spread from each vertex over `window` mm, rising to 1, so that the
        // pathways reaching the path near a corner can take it.
        const double spread = std::max(p.seam_params.window, 2 * res);
        auto seam_cost_at = [&](size_t k, double along, double len) {
            double v = 1.0;
            if (along <= spread) v = std::min(v, vis[k] + (1 - vis[k]) * along / spread);
            const size_t k2 = (k + 1) % n;
            if (len - along <= spread)
                v = std::min(v, vis[k2] + (1 - vis[k2]) * (len - along) / spread);
            return v;
        };
        for (size_t k = 0; k < n; ++k) {
            Vec2 a = st.points[k], c = st.points[(k + 1) % n];
            double len = distance(a, c);
            int steps = std::max(1, int(std::ceil(len / (res * 0.7))));
            for (int t = 0; t < steps; ++t) {
                double u = double(t) / steps;
                Vec2 q = a + (c - a) * u;
                double v = 1.0;
                if (seams)
                    v = seam_cost_at(k, u * len, len);
                else {
                    v = st.role == Role::ExternalPerimeter ? 1.0 : 0.3;
                    if (p.seam == SeamMode::Nearest) v = 0;
                }
                add_print(q, v);
            }
        }
        for (int i = 0; i < ne; ++i) {
            if (i == e) continue;
            for_each_path_pixel(f, translate(Paths{st.points}, off[i] * -1.0)[0], true,
                                [&](int a, int c) {
                                    if (f.inside(a, c)) bl.add(cell_of(a, c), -1, NodeKind::Ghost);
                                });
        }
    }
    const int sites_end = g.size();
    // End points of open paths are sites (pathways go around them) but no medial pathways are
    // drawn between them: the Voronoi network of infill ends would be most of the graph.
    std::vector<char> open_node(size_t(sites_end), 0);
    for (int n = 0; n < sites_end; ++n)
        open_node[n] = g.stroke[n] >= 0 && !in.strokes[g.stroke[n]].closed;
    auto open_end = [&](int cell) {
        for (int m = bl.head[cell]; m >= 0; m = bl.next[m])
            if (m < sites_end && open_node[m]) return true;
        return false;
    };
    // Nearest print/ghost node of every cell (all nodes so far are sites).
    std::vector<SiteXY>& near = sc.near;
    nearest_sites(
        w, h, [&](size_t k) { return bl.head[k] >= 0; }, near);
    auto site_cell = [&](int c) { return near[c].x < 0 ? -1 : near[c].y * w + near[c].x; };
    constexpr long kFar = 1L << 40;
    auto dist2 = [&](int i, int j) {  // squared pixels to the closest site
        const SiteXY s = near[size_t(j) * w + i];
        if (s.x < 0) return kFar;
        const long di = i - s.x, dj = j - s.y;
        return di * di + dj * dj;
    };
    const double min_medial = std::max(2.0, p.nozzle / res);
    // The squared pixel distances are integers: compared with the thresholds' ceilings (d >= x
    // exactly when d >= ceil(x)), no conversion per cell.
    const long r2 = long(std::ceil(radius_px * radius_px)),
               min_medial2 = long(std::ceil(min_medial * min_medial));
    // Go-around pathways: cells at go_around distance. Medial pathways: both sides of cell
    // edges where the closest sites are far apart.
    // The squared distances of rows j - 1, j, j + 1, each computed once (a column of
    // kNoSiteDistance each side; rows outside the grid all kNoSiteDistance).
    std::vector<std::int32_t> row_d[3];
    for (auto& r : row_d) r.assign(size_t(w) + 2, kNoSiteDistance);
    auto fill_row = [&](int j, std::vector<std::int32_t>& r) {
        if (j < 0 || j >= h)
            std::fill(r.begin(), r.end(), kNoSiteDistance);
        else
            site_distances_row(near.data() + size_t(j) * w, j, w, r.data() + 1);
    };
    fill_row(0, row_d[1]);
    fill_row(1, row_d[2]);
    const std::int32_t r2_32 = std::int32_t(std::min<long>(r2, kNoSiteDistance)),
                       m2_32 = std::int32_t(std::min<long>(min_medial2, kNoSiteDistance));
    for (int j = 0; j < h; ++j) {
        const std::int32_t* dp = row_d[0].data() + 1;  // row j - 1
        const std::int32_t* dc = row_d[1].data() + 1;
        const std::int32_t* dn = row_d[2].data() + 1;  // row j + 1
        const SiteXY* nrow = near.data() + size_t(j) * w;
        // (only the cells that can get a node; the same tests, in the same order)
        for_each_pathway_cell(
            dp, dc, dn, nrow, j + 1 < h ? nrow + w : nullptr, w, r2_32, m2_32, [&](int i) {
                const int c = cell_of(i, j);
                const long d = dc[i] == kNoSiteDistance ? kFar : dc[i];
                if (d >= r2 && d < kFar) {
                    bool edge = (i > 0 && dc[i - 1] < r2) || (i + 1 < w && dc[i + 1] < r2) ||
                                (j > 0 && dp[i] < r2) || (j + 1 < h && dn[i] < r2);
                    if (edge) bl.add(c, -1, NodeKind::GoAround);
                }
                if (d < min_medial2 || d >= kFar) return;
                for (int dir = 0; dir < 2; ++dir) {
                    int a = i + (dir == 0), bj = j + (dir == 1);
                    if (a >= w || bj >= h) continue;
                    const SiteXY s1 = near[c], s2 = near[cell_of(a, bj)];
                    if (s2.x < 0 || (s1.x == s2.x && s1.y == s2.y)) continue;
                    // Gaps narrower than two nozzle widths get no pathway (nothing travels between
                    // neighbouring perimeters); sites must see the cell at more than ~60° apart.
                    const long d2 = dir == 0 ? dc[a] : dn[i], dm = std::min(d, d2);
                    if (dm < min_medial2) continue;
                    const long sx = s1.x - s2.x, sy = s1.y - s2.y, sep = sx * sx + sy * sy;
                    if (sep > std::max(16L, dm) && !open_end(s1.y * w + s1.x) &&
                        !open_end(s2.y * w + s2.x)) {
                        bl.add(c, -1, NodeKind::Medial);
                        bl.add(cell_of(a, bj), -1, NodeKind::Medial);
                    }
                }
            });
        std::swap(row_d[0], row_d[1]);
        std::swap(row_d[1], row_d[2]);
        fill_row(j + 2, row_d[2]);
    }
    add_rampart_pathways(bl, f, in.channel, off);

    // Penalty of a carriage cell: Σ_i Mi · ao at nozzle i's position, looked up in the colour
    // image (its pixels on the same lattice as the carriage grid, nozzle i shifted by whole
    // pixels: offsets are rounded to the resolution).
    if (p.printed_only)
        bead_colour_image(in.strokes, in.strokes_below, f, sc.colour);
    else
        colour_image(in.regions, in.regions_below, f, sc.colour, sc.colour_tmp);
    const Bitmap& colour = sc.colour;
    std::vector<int> shift_i(ne), shift_j(ne);
    for (int e = 0; e < ne; ++e) {
        shift_i[e] = int(std::lround((f.origin.x + off[e].x - colour.frame.origin.x) / res));
        shift_j[e] = int(std::lround((f.origin.y + off[e].y - colour.frame.origin.y) / res));
    }
    if (sc.pen.size() < size_t(w) * h) {
        sc.pen.resize(size_t(w) * h);
        sc.pen_stamp.resize(size_t(w) * h, 0);
    }
    if (++sc.generation == 0) {  // wrapped: forget every stamp
        std::fill(sc.pen_stamp.begin(), sc.pen_stamp.end(), 0);
        sc.generation = 1;
    }
    // Without visibility the penalty only depends on how many nozzles are over a mismatching
    // colour: counted for the whole grid in one row-major pass (a byte per cell), the edge
    // costing then reads a small grid instead of filling a lazy float cache at random.
    const bool dense = !in.ao && ne <= 4;
    // A count byte: nozzles over a mismatch counted in full (low nibble) and, printed_only, over
    // another colour's bead of this layer (high nibble, future_weight of it here).
    float pen_of_count[256], full[16] = {0};
    for (int k = 1; k < 16; ++k) full[k] = full[k - 1] + float(p.mismatch);
    const float future = float(p.mismatch * p.future_weight);
    for (int k = 0; k < 256; ++k) pen_of_count[k] = full[k & 15] + float(k >> 4) * future;
    // Weight of a nozzle over colour image pixel c: 1, future_weight (printed_only, another
    // colour's bead of this layer, the rest added once printed), or 0.
    auto weight_over = [&](unsigned c, unsigned own) {
        switch (over_other(c, own)) {
            case Over::Below:
                return 1.0;
            case Over::Here:
                return p.printed_only ? p.future_weight : 1.0;
            default:
                return 0.0;
        }
    };
    // dense: the count byte of a cell also has bit 7 set where some nozzle is over another
    // colour's bead of this slice (printed_only: a later bit, see below), so that the edge
    // costing reads one byte per cell; the counts stay below 8 (at most 4 nozzles).
    constexpr std::uint8_t kLaterBit = 0x80;
    if (dense) {
        sc.mismatches.assign(size_t(w) * h, 0);
        // The later bits in the same pass (later_mismatch_bits, nozzles up to 4 here).
        if (p.printed_only) g.later.assign(size_t(w) * h, 0);
        for (int e = 0; e < ne && e < 4; ++e) {
            std::uint8_t bad[256], later[256];
            const unsigned own = 1u << e;
            for (unsigned c = 0; c < 256; ++c) {
                const double wt = weight_over(c, own);
                bad[c] = wt == 1.0 ? 1 : wt > 0 ? 16 : 0;
                later[c] = over_other(c, own) == Over::Here ? std::uint8_t(own) : 0;
            }
            const bool with_later = p.printed_only;
            for_each_shifted_row(colour, shift_i[e], shift_j[e], w, h,
                                 [&](int j, const std::uint8_t* src, int i0, int i1) {
                                     std::uint8_t* dst = sc.mismatches.data() + size_t(j) * w;
                                     if (!with_later) {
                                         for (int i = i0; i < i1; ++i) dst[i] += bad[src[i]];
                                         return;
                                     }
                                     std::uint8_t* lat = g.later.data() + size_t(j) * w;
                                     for (int i = i0; i < i1; ++i) {
                                         const std::uint8_t l = later[src[i]];
                                         dst[i] = std::uint8_t(dst[i] + bad[src[i]]) |
                                                  (l ? kLaterBit : 0);
                                         lat[i] |= l;
                                     }
                                 });
        }
    }
    auto pen_at_ij = [&](int i, int j) {
        const size_t cell = size_t(j) * w + i;
        if (dense) return pen_of_count[sc.mismatches[cell] & ~kLaterBit];
        if (sc.pen_stamp[cell] == sc.generation) return sc.pen[cell];
        float sum = 0;
        for (int e = 0; e < ne; ++e) {
            // Over another colour of this slice, or of the one below where this slice will
            // not bury the string under the nozzle's own colour.
            const double wt = weight_over(colour.get(i + shift_i[e], j + shift_j[e], 0), 1u << e);
            if (wt > 0)
                sum += float(wt * p.mismatch * (in.ao ? in.ao(f.center(i, j) + off[e]) : 1.0));
        }
        sc.pen_stamp[cell] = sc.generation;
        sc.pen[cell] = sum;
        return sum;
    };
    if (p.printed_only && !dense) g.later = later_mismatch_bits(colour, shift_i, shift_j, w, h);

    // Edges.
    std::vector<std::pair<int, int>>& edges = sc.edges;  // (from, to), capacity kept per thread
    edges.clear();
    const int n_nodes = g.size();
    // The cell lists are loaded at random (print nodes go along strokes): the three rows of the
    // node kAhead further are fetched meanwhile.
    constexpr int kAhead = 8;
    const long cells = long(w) * h;
    for (int n = 0; n < n_nodes; ++n) {
        if (n + kAhead < n_nodes)
            for (long k : {long(g.cell[n + kAhead]) - w, long(g.cell[n + kAhead]),
                           long(g.cell[n + kAhead]) + w})
                if (k >= 0 && k < cells) __builtin_prefetch(bl.head.data() + k);
        const int ci = g.cell[n] % w, cj = g.cell[n] / w;
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
                int a = ci + di, c = cj + dj;
                if (!f.inside(a, c)) continue;
                for (int m = bl.head[cell_of(a, c)]; m >= 0; m = bl.next[m])
                    if (m != n) edges.push_back({n, m});
            }
    }
    // Pathway nodes near the print connect to it; of the farther ones (medial curves far from
    // everything, e.g. between a small part and its ghost) one in 16 does, enough to link them.
    const double link_radius = 1.5 * radius_px + 2;
    auto in_N = [&](int n) {
        if (bl.rampart[n]) return true;
        if (n < sites_end) return false;
        return dist2(g.cell[n] % w, g.cell[n] / w) <= link_radius * link_radius ||
               (unsigned(g.cell[n]) * 2654435761u) >> 28 == 0;
    };
    // (site cell, node) of the pathway nodes linked to a site, grouped by sorting below (the
    // nodes of a group in increasing order, as they were found).
    std::vector<std::pair<int, int>>& groups = sc.groups;
    groups.clear();
    for (int n = 0; n < n_nodes; ++n) {
        if (!in_N(n)) continue;
        int s = site_cell(g.cell[n]);
        if (s < 0 || s == g.cell[n]) continue;
        for (int m = bl.head[s]; m >= 0; m = bl.next[m]) {
            edges.push_back({n, m});
            edges.push_back({m, n});
        }
        groups.push_back({s, n});
    }
    // Open-path ends (infill) link to the closest nodes around them, and cyclic paths have
    // rungs every millimetre to their neighbours, one per quadrant: no pathway runs in gaps
    // narrower than two nozzle widths (nested perimeters) nor reaches small infill cells.
    const int window = int(std::ceil(2 * p.nozzle / res)) + 2;
    // The disc of the window as one span of columns per row (the largest |di| in it).
    std::vector<int> span(size_t(2 * window + 1));
    for (int dj = -window; dj <= window; ++dj) {
        int r = 0;
        while (long(r + 1) * (r + 1) + long(dj) * dj <= long(window) * window) ++r;
        span[dj + window] = r;
    }
    auto link_around = [&](int n, bool any_kind) {
        const int ci = g.cell[n] % w, cj = g.cell[n] / w;
        int best[4] = {-1, -1, -1, -1};
        long best_d[4] = {1L << 40, 1L << 40, 1L << 40, 1L << 40};
        for (int dj = -window; dj <= window; ++dj) {  // rows, then columns: the scan order
            const int c = cj + dj;
            if (c < 0 || c >= h) continue;
            const int r = span[dj + window], lo = std::max(-r, -ci), hi = std::min(r, w - 1 - ci);
            const int* cells = bl.head.data() + size_t(c) * w + ci;
            for (int di = lo; di <= hi; ++di) {
                if (cells[di] < 0 || std::abs(di) + std::abs(dj) <= 2) continue;
                const long d2 = long(di) * di + long(dj) * dj;
                const int q = (di >= 0 ? 0 : 1) + (dj >= 0 ? 0 : 2);
                for (int m = cells[di]; m >= 0; m = bl.next[m])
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
    };
    // The fixed start of a rampart wall links to the closest pathway node of every kind around
    // it (the channel is half the wall spacing away, beyond the rungs' reach).
    auto link_fixed = [&](int n, int radius) {
        const int ci = g.cell[n] % w, cj = g.cell[n] / w;
        int best[5] = {-1, -1, -1, -1, -1};
        long best_d[5] = {1L << 40, 1L << 40, 1L << 40, 1L << 40, 1L << 40};
        for (int dj = -radius; dj <= radius; ++dj)
            for (int di = -radius; di <= radius; ++di) {
                const int a = ci + di, c = cj + dj;
                if (!f.inside(a, c)) continue;
                const long d2 = long(di) * di + long(dj) * dj;
                for (int m = bl.head[cell_of(a, c)]; m >= 0; m = bl.next[m]) {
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
    };
    const int rung_every = std::max(1, int(std::lround(1.0 / res)));
    for (int s = 0; s < int(in.strokes.size()); ++s) {
        const std::vector<int>& nodes = g.stroke_nodes[s];
        if (in.strokes[s].role == Role::Rampart) {
            for (int n : nodes) link_fixed(n, int(std::ceil(p.fixed_link_radius / res)));
            continue;
        }
        if (!in.strokes[s].closed) {
            for (int n : nodes) link_around(n, false);
            continue;
        }
        for (size_t k = 0; k < nodes.size(); ++k)  // good seam corners get their own ways in
            if (k % rung_every == 0 || g.visibility[nodes[k]] < 0.5f)
                link_around(nodes[k], g.visibility[nodes[k]] < 0.5f);
    }
    // Straight edges the pathways miss (straight_links.h).
    if (p.open_link_radius > 0) link_open_ends(g, in, p.open_link_radius, edges);
    if (p.loop_link_radius > 0)
        link_open_ends_to_loops(g, in, p.loop_link_radius, rung_every, edges);
    std::sort(groups.begin(), groups.end());
    std::vector<int> grp;
    struct Around {
        double angle;
        int node;
        Vec2 dir;  // unit vector from the site
    };
    std::vector<Around> by_angle;
    for (size_t g0 = 0, g1 = 0; g0 < groups.size(); g0 = g1) {
        const int s = groups[g0].first;
        grp.clear();
        for (g1 = g0; g1 < groups.size() && groups[g1].first == s; ++g1)
            grp.push_back(groups[g1].second);
        if (grp.size() < 2) continue;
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
    if (p.seam_relative)  // a loop must have a seam: only one worse than its best one costs
        // (after the rungs: those go to the absolutely good corners)
        for (int s = 0; s < int(in.strokes.size()); ++s) {
            const std::vector<int>& nodes = g.stroke_nodes[s];
            if (nodes.empty() || !in.strokes[s].closed || in.strokes[s].role == Role::Rampart)
                continue;
            float lo = 1;
            for (int n : nodes) lo = std::min(lo, g.visibility[n]);
            for (int n : nodes) g.visibility[n] -= lo;
        }
    // Costs and CSR.
    // An edge's cost and its later kind (0 none of its cells has a later bit, 1 some, 2 some
    // and a rampart edge).
    auto edge_cost = [&](int a, int c) -> std::pair<float, std::uint8_t> {
        const int ai = g.cell[a] % w, aj = g.cell[a] / w, bi = g.cell[c] % w, bj = g.cell[c] / w;
        float m = 0;
        unsigned later = 0;
        if (dense) {  // one byte per cell; a cell without mismatch adds 0 to m and is skipped
            const std::uint8_t* code = sc.mismatches.data();
            for_each_edge_cell(ai, aj, bi, bj, [&](int i, int j, int weight) {
                const unsigned c = code[size_t(j) * w + i];
                if (c == 0) return;
                m += float(weight) * pen_of_count[c & ~unsigned(kLaterBit)];
                later |= c & kLaterBit;
            });
        } else
            for_each_edge_cell(ai, aj, bi, bj, [&](int i, int j, int weight) {
                m += float(weight) * pen_at_ij(i, j);
                if (!g.later.empty()) later |= g.later[size_t(j) * w + i];
            });
        double len = std::sqrt(double((bi - ai) * (bi - ai) + (bj - aj) * (bj - aj))) * res;
        double z = 0;
        if (g.stroke[a] >= 0 && g.stroke[c] < 0) z = g.visibility[a];
        if (g.stroke[c] >= 0 && g.stroke[a] < 0) z = g.visibility[c];
        const bool ring = bl.rampart[a] && bl.rampart[c];
        const std::uint8_t later_kind = !later ? 0 : ring ? 2 : 1;
        const double travel = p.wd * len / (ring ? p.rampart_discount : 1.0);
        double cost = travel + (m * res + p.seam_weight * z) /
                                   (ring && p.discount_penalty ? p.rampart_discount : 1.0);
        return {float(cost), later_kind};
    };
    build_csr(g, edges, n_nodes, edge_cost);
    for (int c : g.cell) sc.head[c] = -1;  // the buffer stays all -1 for the next layer
    return g;
}

}  // namespace fab::cleancolor
