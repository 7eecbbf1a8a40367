#include "slicer/mesh_slicer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <limits>

namespace fab::slicer {

namespace {

struct Segment {
    std::uint64_t start_edge, end_edge;
    Vec2 a, b;
};

std::uint64_t edge_key(int u, int v) {
    if (u > v) std::swap(u, v);
    return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

// The crossing of edge (u, v) with the plane, computed from the lower index so that both
// triangles sharing the edge get bit-identical points.
Vec2 crossing(const std::vector<Vec3>& vs, int u, int v, double z) {
    if (u > v) std::swap(u, v);
    const Vec3& p = vs[size_t(u)];
    const Vec3& q = vs[size_t(v)];
    double t = (z - p.z) / (q.z - p.z);
    return {p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t};
}

// Segments of one plane; the interior of the solid is on the left of a -> b.
std::vector<Segment> plane_segments(const Mesh& m, const std::vector<int>& tris, double z) {
    std::vector<Segment> segs;
    segs.reserve(tris.size());
    for (int t : tris) {
        const auto& tri = m.triangles[size_t(t)];
        bool above[3];
        for (int k = 0; k < 3; ++k) above[k] = m.vertices[size_t(tri[k])].z >= z;
        if (above[0] == above[1] && above[1] == above[2]) continue;
        Segment s{};
        for (int k = 0; k < 3; ++k) {
            int u = tri[k], v = tri[(k + 1) % 3];
            if (above[k] && !above[(k + 1) % 3]) {
                s.start_edge = edge_key(u, v);
                s.a = crossing(m.vertices, u, v, z);
            } else if (!above[k] && above[(k + 1) % 3]) {
                s.end_edge = edge_key(u, v);
                s.b = crossing(m.vertices, u, v, z);
            }
        }
        segs.push_back(s);
    }
    return segs;
}

struct Chains {
    Paths closed;
    std::vector<Path> open;
};

Chains chain_segments(const std::vector<Segment>& segs) {
    std::vector<std::pair<std::uint64_t, int>> by_start(segs.size());
    for (size_t k = 0; k < segs.size(); ++k) by_start[k] = {segs[k].start_edge, int(k)};
    std::sort(by_start.begin(), by_start.end());
    std::vector<std::pair<std::uint64_t, int>> by_end(segs.size());
    for (size_t k = 0; k < segs.size(); ++k) by_end[k] = {segs[k].end_edge, int(k)};
    std::sort(by_end.begin(), by_end.end());
    std::vector<char> used(segs.size(), 0);
    auto find_in = [&](const std::vector<std::pair<std::uint64_t, int>>& index,
                       std::uint64_t edge) {
        auto it = std::lower_bound(index.begin(), index.end(),
                                   std::make_pair(edge, std::numeric_limits<int>::min()));
        for (; it != index.end() && it->first == edge; ++it)
            if (!used[size_t(it->second)]) return it->second;
        return -1;
    };
    auto next_of = [&](std::uint64_t edge) { return find_in(by_start, edge); };
    auto prev_of = [&](std::uint64_t edge) { return find_in(by_end, edge); };
    Chains out;
    for (size_t s0 = 0; s0 < segs.size(); ++s0) {
        if (used[s0]) continue;
        used[s0] = 1;
        Path chain{segs[s0].a, segs[s0].b};
        std::uint64_t first = segs[s0].start_edge;
        std::uint64_t end = segs[s0].end_edge;
        bool closed = false;
        while (true) {
            if (end == first) {
                closed = true;
                break;
            }
            int n = next_of(end);
            if (n < 0) break;
            used[size_t(n)] = 1;
            chain.push_back(segs[size_t(n)].b);
            end = segs[size_t(n)].end_edge;
        }
        if (closed) {
            chain.pop_back();  // the last point repeats the first
            if (chain.size() >= 3) out.closed.push_back(std::move(chain));
        } else {
            // extend backwards from the first segment so that an open chain comes out whole
            Path head;
            while (true) {
                int p = prev_of(first);
                if (p < 0) break;
                used[size_t(p)] = 1;
                head.push_back(segs[size_t(p)].a);
                first = segs[size_t(p)].start_edge;
            }
            std::reverse(head.begin(), head.end());
            chain.insert(chain.begin(), head.begin(), head.end());
            out.open.push_back(std::move(chain));
        }
    }
    return out;
}

// Joins open chains greedily: each chain's end to the nearest start (its own included).
void join_open(Chains& c, double max_gap, long& joined, long& dropped) {
    std::vector<Path>& open = c.open;
    std::vector<char> alive(open.size(), 1);
    for (size_t i = 0; i < open.size(); ++i) {
        while (alive[i]) {
            Vec2 end = open[i].back();
            double best = max_gap;
            int best_j = -1;
            for (size_t j = 0; j < open.size(); ++j) {
                if (!alive[j]) continue;
                double d = distance(end, open[j].front());
                if (d < best || (d == best && best_j < 0 && d < max_gap)) {
                    best = d;
                    best_j = int(j);
                }
            }
            if (best_j < 0) {
                alive[i] = 0;
                ++dropped;
            } else if (size_t(best_j) == i) {
                alive[i] = 0;
                ++joined;
                if (open[i].size() >= 3) c.closed.push_back(std::move(open[i]));
            } else {
                ++joined;
                Path& o = open[size_t(best_j)];
                open[i].insert(open[i].end(), o.begin(), o.end());
                alive[size_t(best_j)] = 0;
            }
        }
    }
}

}  // namespace

SlicedMesh slice_mesh(const Mesh& input, const std::vector<double>& zs,
                      const MeshSliceParams& params) {
    Mesh m = input;
    merge_vertices(m, 0.0);
    // Drop degenerate (repeated index) and duplicate triangles.
    {
        std::vector<std::array<int, 3>> keys;
        std::vector<std::array<int, 3>> kept;
        keys.reserve(m.triangles.size());
        for (const auto& t : m.triangles) {
            if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
            // canonical rotation keeping orientation
            int r = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
            keys.push_back({t[size_t(r)], t[size_t((r + 1) % 3)], t[size_t((r + 2) % 3)]});
        }
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
        m.triangles = std::move(keys);
    }
    // Bucket triangles by the planes they span.
    std::vector<int> order(zs.size());
    for (size_t k = 0; k < zs.size(); ++k) order[k] = int(k);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return zs[size_t(a)] < zs[size_t(b)]; });
    std::vector<double> sorted_z(zs.size());
    for (size_t k = 0; k < zs.size(); ++k) sorted_z[k] = zs[size_t(order[k])];
    std::vector<std::vector<int>> buckets(zs.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& tri = m.triangles[t];
        double lo = std::min({m.vertices[size_t(tri[0])].z, m.vertices[size_t(tri[1])].z,
                              m.vertices[size_t(tri[2])].z});
        double hi = std::max({m.vertices[size_t(tri[0])].z, m.vertices[size_t(tri[1])].z,
                              m.vertices[size_t(tri[2])].z});
        // A vertex on the plane counts as above, so the planes with lo < z <= hi cross: a
        // plane through a ring of vertices is cut by the triangles below it.
        auto b = std::upper_bound(sorted_z.begin(), sorted_z.end(), lo);
        auto e = std::upper_bound(sorted_z.begin(), sorted_z.end(), hi);
        for (auto it = b; it != e; ++it) buckets[size_t(it - sorted_z.begin())].push_back(int(t));
    }
    SlicedMesh out;
    out.layers.resize(zs.size());
    std::vector<long> joined(zs.size(), 0), dropped(zs.size(), 0);
    tbb::parallel_for(size_t(0), zs.size(), [&](size_t k) {
        std::vector<Segment> segs = plane_segments(m, buckets[k], sorted_z[k]);
        Chains c = chain_segments(segs);
        if (!c.open.empty()) join_open(c, params.max_join_gap, joined[k], dropped[k]);
        Paths loops = clean(c.closed, 1e-4);
        Paths region = normalize(loops, FillRule::NonZero);
        if (params.closing_radius > 0 && !region.empty())
            region = offset(offset(region, params.closing_radius), -params.closing_radius);
        out.layers[size_t(order[k])] = std::move(region);
    });
    for (size_t k = 0; k < zs.size(); ++k) {
        out.joined_gaps += joined[k];
        out.dropped_chains += dropped[k];
    }
    return out;
}

}  // namespace fab::slicer
