#include "core/mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace fab {

void Bounds3::add(Vec3 p) {
    for (int k = 0; k < 3; ++k) {
        min[k] = std::min(min[k], p[k]);
        max[k] = std::max(max[k], p[k]);
    }
}

Bounds3 Mesh::bounds() const {
    Bounds3 b;
    for (const Vec3& v : vertices) b.add(v);
    return b;
}

double Mesh::volume() const {
    double v = 0;
    for (const auto& t : triangles) v += dot(vertices[t[0]], cross(vertices[t[1]], vertices[t[2]]));
    return v / 6.0;
}

double Mesh::surface_area() const {
    double a = 0;
    for (const auto& t : triangles)
        a += norm(cross(vertices[t[1]] - vertices[t[0]], vertices[t[2]] - vertices[t[0]]));
    return a / 2.0;
}

void Mesh::transform(const std::array<double, 12>& m) {
    for (Vec3& v : vertices) {
        Vec3 p = v;
        v = {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3],
             m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
             m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
    }
}

void Mesh::translate(Vec3 d) {
    for (Vec3& v : vertices) v += d;
}

void Mesh::rotate_z(double radians, Vec3 c) {
    double cs = std::cos(radians), sn = std::sin(radians);
    for (Vec3& v : vertices) {
        double x = v.x - c.x, y = v.y - c.y;
        v.x = c.x + cs * x - sn * y;
        v.y = c.y + sn * x + cs * y;
    }
}

void Mesh::append(const Mesh& o) {
    int base = int(vertices.size());
    vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
    for (auto t : o.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

Bounds3 Model::bounds() const {
    Bounds3 b;
    for (const Volume& v : volumes)
        for (const Vec3& p : v.mesh.vertices) b.add(p);
    return b;
}

long merge_vertices(Mesh& m, double eps) {
    std::vector<int> remap(m.vertices.size());
    std::vector<Vec3> kept;
    if (eps <= 0) {
        std::map<std::array<double, 3>, int> index;
        for (size_t k = 0; k < m.vertices.size(); ++k) {
            const Vec3& v = m.vertices[k];
            auto [it, inserted] = index.try_emplace({v.x, v.y, v.z}, int(kept.size()));
            if (inserted) kept.push_back(v);
            remap[k] = it->second;
        }
    } else {
        // Hash on a grid of cell size eps, checking neighbouring cells.
        auto key = [&](long long a, long long b, long long c) {
            return (a * 73856093) ^ (b * 19349663) ^ (c * 83492791);
        };
        std::unordered_multimap<long long, int> grid;
        for (size_t k = 0; k < m.vertices.size(); ++k) {
            const Vec3& v = m.vertices[k];
            long long cx = std::llround(std::floor(v.x / eps)),
                      cy = std::llround(std::floor(v.y / eps)),
                      cz = std::llround(std::floor(v.z / eps));
            int found = -1;
            for (int dx = -1; dx <= 1 && found < 0; ++dx)
                for (int dy = -1; dy <= 1 && found < 0; ++dy)
                    for (int dz = -1; dz <= 1 && found < 0; ++dz) {
                        auto range = grid.equal_range(key(cx + dx, cy + dy, cz + dz));
                        for (auto it = range.first; it != range.second; ++it)
                            if (norm(kept[it->second] - v) <= eps) {
                                found = it->second;
                                break;
                            }
                    }
            if (found < 0) {
                found = int(kept.size());
                kept.push_back(v);
                grid.emplace(key(cx, cy, cz), found);
            }
            remap[k] = found;
        }
    }
    long removed = long(m.vertices.size() - kept.size());
    m.vertices = std::move(kept);
    std::vector<std::array<int, 3>> tris;
    tris.reserve(m.triangles.size());
    for (auto t : m.triangles) {
        t = {remap[t[0]], remap[t[1]], remap[t[2]]};
        if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) tris.push_back(t);
    }
    m.triangles = std::move(tris);
    return removed;
}

namespace {

// Solids touching along an edge (k > 2 triangles on it): sorted by angle around the edge, each
// triangle is joined with its neighbour across the wedge of material it bounds, so touching
// solids stay separate shells (as admesh counts them).
template <class Root>
void join_around_edge(const Mesh& m, long long a, long long b, const std::vector<int>& tris,
                      std::vector<int>& parent, Root& root) {
    Vec3 pa = m.vertices[a], d = normalized(m.vertices[b] - pa);
    Vec3 u = normalized(std::abs(d.x) < 0.9 ? cross(d, Vec3{1, 0, 0}) : cross(d, Vec3{0, 1, 0}));
    Vec3 w = cross(d, u);
    struct Fan {
        double angle;
        bool inside_ahead;  // the material lies towards increasing angle
        int tri;
    };
    std::vector<Fan> fan;
    for (int t : tris) {
        const auto& tri = m.triangles[t];
        int c =
            tri[0] != a && tri[0] != b ? tri[0] : (tri[1] != a && tri[1] != b ? tri[1] : tri[2]);
        Vec3 r = m.vertices[c] - pa;
        Vec3 normal =
            cross(m.vertices[tri[1]] - m.vertices[tri[0]], m.vertices[tri[2]] - m.vertices[tri[0]]);
        fan.push_back({std::atan2(dot(r, w), dot(r, u)), dot(normal, cross(d, r)) < 0, t});
    }
    std::sort(fan.begin(), fan.end(), [](const Fan& x, const Fan& y) { return x.angle < y.angle; });
    for (size_t k = 0; k < fan.size(); ++k)
        if (fan[k].inside_ahead) parent[root(fan[k].tri)] = root(fan[(k + 1) % fan.size()].tri);
}

}  // namespace

MeshCheck check_mesh(const Mesh& m) {
    MeshCheck c;
    struct EdgeUse {
        int count = 0, first = -1, second = -1;
    };
    std::unordered_map<long long, EdgeUse> edges;  // undirected edge -> triangles using it
    std::map<std::array<int, 3>, int> seen;
    edges.reserve(m.triangles.size() * 3);
    const long long n = static_cast<long long>(m.vertices.size());
    for (size_t ti = 0; ti < m.triangles.size(); ++ti) {
        const auto& t = m.triangles[ti];
        Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], d = m.vertices[t[2]];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || norm(cross(b - a, d - a)) == 0)
            ++c.degenerate_triangles;
        std::array<int, 3> s = t;
        std::sort(s.begin(), s.end());
        if (seen[s]++) ++c.duplicate_triangles;
        for (int k = 0; k < 3; ++k) {
            long long u = t[k], v = t[(k + 1) % 3];
            if (u > v) std::swap(u, v);
            EdgeUse& e = edges[u * n + v];
            (e.count++ == 0 ? e.first : e.second) = int(ti);
        }
    }
    // Union-find over triangles for the shells.
    std::vector<int> parent(m.triangles.size());
    for (size_t k = 0; k < parent.size(); ++k) parent[k] = int(k);
    auto root = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::unordered_map<long long, std::vector<int>> crowded;  // edges of more than two triangles
    for (const auto& [key, e] : edges) {
        if (e.count == 1)
            ++c.open_edges;
        else if (e.count > 2)
            ++c.non_manifold_edges, crowded[key];
        if (e.count == 2) parent[root(e.first)] = root(e.second);
    }
    if (!crowded.empty()) {
        for (size_t ti = 0; ti < m.triangles.size(); ++ti)
            for (int k = 0; k < 3; ++k) {
                long long u = m.triangles[ti][k], v = m.triangles[ti][(k + 1) % 3];
                auto it = crowded.find(std::min(u, v) * n + std::max(u, v));
                if (it != crowded.end()) it->second.push_back(int(ti));
            }
        for (const auto& [key, tris] : crowded)
            join_around_edge(m, key / n, key % n, tris, parent, root);
    }
    std::unordered_map<int, double> volume;  // six times each shell's signed volume
    for (size_t ti = 0; ti < m.triangles.size(); ++ti) {
        const auto& t = m.triangles[ti];
        volume[root(int(ti))] += dot(m.vertices[t[0]], cross(m.vertices[t[1]], m.vertices[t[2]]));
    }
    c.parts = long(volume.size());
    for (const auto& [shell, v] : volume) c.pieces += v > 0;
    return c;
}

}  // namespace fab
