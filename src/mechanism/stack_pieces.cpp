#include "mechanism/stack_pieces.h"

#include <algorithm>
#include <numeric>

namespace fab::mechanism {

namespace {

int root(std::vector<int>& parent, int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

}  // namespace

StackPieces stack_pieces(const std::vector<Slab>& slabs) {
    StackPieces out;
    std::vector<std::vector<int>> of_slab(slabs.size());
    for (size_t s = 0; s < slabs.size(); ++s)
        for (const PolygonWithHoles& p : to_polygons(slabs[s].section)) {
            Paths shape{p.outer};
            shape.insert(shape.end(), p.holes.begin(), p.holes.end());
            of_slab[s].push_back(static_cast<int>(out.regions.size()));
            out.regions.push_back({static_cast<int>(s), shape, 0});
        }
    std::vector<int> parent(out.regions.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (size_t s = 0; s + 1 < slabs.size(); ++s) {
        if (std::abs(slabs[s].z1 - slabs[s + 1].z0) > 1e-9) continue;
        for (int a : of_slab[s])
            for (int b : of_slab[s + 1]) {
                const Bounds2 ba = bounds(out.regions[a].shape), bb = bounds(out.regions[b].shape);
                if (ba.max.x < bb.min.x || bb.max.x < ba.min.x || ba.max.y < bb.min.y ||
                    bb.max.y < ba.min.y)
                    continue;
                if (area(intersection(out.regions[a].shape, out.regions[b].shape)) > 1e-6)
                    parent[root(parent, a)] = root(parent, b);
            }
    }
    std::vector<int> label(out.regions.size(), -1);
    for (size_t k = 0; k < out.regions.size(); ++k) {
        int r = root(parent, static_cast<int>(k));
        if (label[r] < 0) {
            label[r] = static_cast<int>(out.volume.size());
            out.volume.push_back(0);
        }
        out.regions[k].piece = label[r];
        const Slab& sl = slabs[out.regions[k].slab];
        out.volume[label[r]] += area(out.regions[k].shape) * (sl.z1 - sl.z0);
    }
    return out;
}

int StackPieces::largest() const {
    return volume.empty()
               ? -1
               : static_cast<int>(std::max_element(volume.begin(), volume.end()) - volume.begin());
}

bool StackPieces::joins(double za0, double za1, double zb0, double zb1,
                        const std::vector<Slab>& slabs) const {
    std::vector<char> in_a(volume.size(), 0), in_b(volume.size(), 0);
    for (const Region& r : regions) {
        const Slab& s = slabs[r.slab];
        if (s.z0 < za1 - 1e-9 && s.z1 > za0 + 1e-9) in_a[r.piece] = 1;
        if (s.z0 < zb1 - 1e-9 && s.z1 > zb0 + 1e-9) in_b[r.piece] = 1;
    }
    for (size_t p = 0; p < volume.size(); ++p)
        if (in_a[p] && in_b[p]) return true;
    return false;
}

std::vector<Slab> keep_piece(const std::vector<Slab>& slabs, const StackPieces& pieces, int piece) {
    std::vector<Slab> out = slabs;
    for (Slab& s : out) s.section.clear();
    for (const StackPieces::Region& r : pieces.regions)
        if (r.piece == piece)
            out[r.slab].section.insert(out[r.slab].section.end(), r.shape.begin(), r.shape.end());
    while (!out.empty() && out.back().section.empty()) out.pop_back();
    while (!out.empty() && out.front().section.empty()) out.erase(out.begin());
    return out;
}

}  // namespace fab::mechanism
