#include "slicer/support_points.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/bitmap.h"

namespace fab::slicer {

namespace {

struct Sample {
    Vec2 p;
    double s;  // curvilinear abscissa along the path
    bool unsupported;
};
struct TestedPath {
    bool perimeter, closed;
    double length;
    std::vector<Sample> samples;
};

bool considered(Role r) {
    return r != Role::SkirtBrim && r != Role::SupportMaterial &&
           r != Role::SupportMaterialInterface && r != Role::Rampart && r != Role::Refill;
}

// Segment endpoints after splitting segments longer than max_segment into equal parts.
void resample(const ExtrusionPath& path, double max_segment, TestedPath& out) {
    const Path& pl = path.polyline;
    size_t n = pl.size();
    size_t segs = path.closed ? n : n - 1;
    double s = 0;
    out.samples.push_back({pl[0], 0, false});
    for (size_t k = 0; k < segs; ++k) {
        Vec2 a = pl[k], b = pl[(k + 1) % n];
        double len = distance(a, b);
        int parts = std::max(1, int(std::ceil(len / max_segment - 1e-9)));
        for (int i = 1; i <= parts; ++i) {
            double t = double(i) / parts;
            bool last = path.closed && k + 1 == segs && i == parts;  // back at the start
            if (!last) out.samples.push_back({a + (b - a) * t, s + len * t, false});
        }
        s += len;
    }
    out.length = s;
}

std::vector<TestedPath> test_layer(const Layer& layer, const Layer* below,
                                   const SupportPointParams& p) {
    std::vector<TestedPath> out;
    Bounds2 b;
    for (const ExtrusionPath& e : layer.paths) {
        if (!considered(e.role) || e.polyline.size() < 2) continue;
        TestedPath t;
        t.perimeter = is_perimeter(e.role);
        t.closed = e.closed;
        resample(e, p.max_segment, t);
        for (const Sample& s : t.samples) b.add(s.p);
        out.push_back(std::move(t));
    }
    if (!below || out.empty()) return out;  // the first layer rests on the bed
    Paths support;
    for (const LayerRegion& r : below->regions)
        support.insert(support.end(), r.slices.begin(), r.slices.end());
    const double r = p.nozzle_diameter / 2;
    b.min -= Vec2{r + p.pixel, r + p.pixel};
    b.max += Vec2{r + p.pixel, r + p.pixel};
    // runs of the image instead of its pixels: the samples look at a small share of them
    const GridFrame frame = GridFrame::covering(b, p.pixel, 2);
    const RasterRuns img = raster_runs(frame, support);
    // pixel offsets of the disk
    std::vector<std::pair<int, int>> disk;
    int rp = int(std::ceil(r / p.pixel));
    for (int dj = -rp; dj <= rp; ++dj)
        for (int di = -rp; di <= rp; ++di)
            if ((di * di + dj * dj) * p.pixel * p.pixel <= r * r) disk.push_back({di, dj});
    const double limit = p.unsupported_fraction * double(disk.size());
    for (TestedPath& t : out) {
        for (Sample& s : t.samples) {
            int ci = frame.col(s.p.x), cj = frame.row(s.p.y);
            int outside = 0;
            for (auto [di, dj] : disk)
                outside += !(frame.inside(ci + di, cj + dj) && in_runs(img, ci + di, cj + dj));
            s.unsupported = outside > limit;
        }
    }
    return out;
}

std::int64_t cell_key(long i, long j) {
    return (std::int64_t(i) << 32) ^ std::int64_t(std::uint32_t(j));
}

}  // namespace

SupportPoints detect_support_points(const std::vector<Layer>& layers, const SupportPointParams& p) {
    std::vector<std::vector<TestedPath>> tested(layers.size());
    tbb::parallel_for(size_t(0), layers.size(), [&](size_t l) {
        tested[l] = test_layer(layers[l], l > 0 ? &layers[l - 1] : nullptr, p);
    });
    SupportPoints out;
    out.per_layer.assign(layers.size(), 0);
    std::unordered_map<std::int64_t, std::vector<Vec3>> grid;  // kept points by (x, y) cell
    auto add = [&](Vec2 q, size_t l) {
        Vec3 v{q.x, q.y, layers[l].z};
        out.points.push_back(v);
        ++out.per_layer[l];
        grid[cell_key(long(std::floor(q.x / p.tau)), long(std::floor(q.y / p.tau)))].push_back(v);
    };
    // Lines 1-5: perimeters, cancelled by kept points of the same perimeter (curvilinear).
    for (size_t l = 0; l < layers.size(); ++l) {
        for (const TestedPath& t : tested[l]) {
            if (!t.perimeter) continue;
            std::vector<double> kept;
            for (const Sample& u : t.samples) {
                if (!u.unsupported) continue;
                bool near = false;
                for (double sv : kept) {
                    double c = std::abs(u.s - sv);
                    if (t.closed) c = std::min(c, t.length - c);
                    if (c < p.tau) near = true;
                }
                if (!near) {
                    kept.push_back(u.s);
                    add(u.p, l);
                }
            }
        }
    }
    // Lines 6-10: other paths, cancelled by kept points at or below in space.
    for (size_t l = 0; l < layers.size(); ++l) {
        double z = layers[l].z;
        for (const TestedPath& t : tested[l]) {
            if (t.perimeter) continue;
            for (const Sample& u : t.samples) {
                if (!u.unsupported) continue;
                long ci = long(std::floor(u.p.x / p.tau)), cj = long(std::floor(u.p.y / p.tau));
                bool near = false;
                for (long di = -1; di <= 1 && !near; ++di)
                    for (long dj = -1; dj <= 1 && !near; ++dj) {
                        auto it = grid.find(cell_key(ci + di, cj + dj));
                        if (it == grid.end()) continue;
                        for (const Vec3& v : it->second)
                            if (v.z <= z + 1e-9 && norm(Vec3{u.p.x, u.p.y, z} - v) < p.tau) {
                                near = true;
                                break;
                            }
                    }
                if (!near) add(u.p, l);
            }
        }
    }
    return out;
}

}  // namespace fab::slicer
