// Ambient occlusion with Embree 3 (the only translation unit that includes it).
#include "slicer/cleancolor/visibility.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace fab::cleancolor {

long long VisibilityGrid::key(int i, int j, int k) {
    const long long b = 1 << 20;
    return ((long long)(i + b / 2) * b + (j + b / 2)) * b + (k + b / 2);
}

float VisibilityGrid::at(Vec3 p, int search) const {
    const int i = int(std::floor(p.x / cell)), j = int(std::floor(p.y / cell)),
              k = int(std::floor(p.z / cell));
    auto it = values.find(key(i, j, k));
    if (it != values.end()) return it->second;
    float sum = 0;
    int count = 0;
    for (int dk = -search; dk <= search; ++dk)
        for (int dj = -search; dj <= search; ++dj)
            for (int di = -search; di <= search; ++di) {
                auto q = values.find(key(i + di, j + dj, k + dk));
                if (q != values.end()) sum += q->second, ++count;
            }
    return count ? sum / count : 0.f;
}

namespace {

// Cosine-weighted hemisphere directions around +Z on a Fibonacci spiral (deterministic).
std::vector<Vec3> hemisphere(int n) {
    std::vector<Vec3> d;
    const double golden = kPi * (3 - std::sqrt(5.0));
    for (int k = 0; k < n; ++k) {
        double u = (k + 0.5) / n, r = std::sqrt(u), phi = k * golden;
        d.push_back({r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u))});
    }
    return d;
}

Vec3 to_frame(Vec3 d, Vec3 nrm) {
    Vec3 t = std::fabs(nrm.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 u = normalized(cross(nrm, t)), v = cross(nrm, u);
    return u * d.x + v * d.y + nrm * d.z;
}

}  // namespace

VisibilityGrid ambient_occlusion(const std::vector<const Mesh*>& meshes, const VisibilityParams& p) {
    VisibilityGrid grid;
    grid.cell = p.cell;
    RTCDevice device = rtcNewDevice(nullptr);
    RTCScene scene = rtcNewScene(device);
    struct Tri {
        Vec3 a, b, c;
    };
    std::vector<Tri> tris;
    for (const Mesh* m : meshes) {
        if (!m || m->triangles.empty()) continue;
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        float* v = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m->vertices.size()));
        for (size_t k = 0; k < m->vertices.size(); ++k) {
            v[3 * k] = float(m->vertices[k].x);
            v[3 * k + 1] = float(m->vertices[k].y);
            v[3 * k + 2] = float(m->vertices[k].z);
        }
        unsigned* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m->triangles.size()));
        for (size_t k = 0; k < m->triangles.size(); ++k) {
            for (int c = 0; c < 3; ++c) idx[3 * k + c] = unsigned(m->triangles[k][c]);
            tris.push_back({m->vertices[m->triangles[k][0]], m->vertices[m->triangles[k][1]],
                            m->vertices[m->triangles[k][2]]});
        }
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene);
    const std::vector<Vec3> dirs = hemisphere(std::max(1, p.rays));
    struct Sample {
        long long key;
        float value;
    };
    std::vector<std::vector<Sample>> per_tri(tris.size());
    tbb::parallel_for(size_t(0), tris.size(), [&](size_t t) {
        const Tri& tr = tris[t];
        Vec3 nrm = cross(tr.b - tr.a, tr.c - tr.a);
        const double area = norm(nrm) / 2;
        if (area <= 0) return;
        nrm = normalized(nrm);
        const double longest = std::max({norm(tr.b - tr.a), norm(tr.c - tr.b), norm(tr.a - tr.c)});
        int m = std::clamp(int(std::ceil(2 * longest / p.cell)), 1, std::max(1, p.max_subdivision));
        RTCIntersectContext ctx;
        for (int a = 0; a < m; ++a)
            for (int b = 0; a + b < m; ++b) {
                double u = (a + 1.0 / 3) / m, w = (b + 1.0 / 3) / m;
                Vec3 q = tr.a + (tr.b - tr.a) * u + (tr.c - tr.a) * w;
                int open = 0;
                for (size_t r = 0; r < dirs.size(); ++r) {
                    Vec3 d = to_frame(dirs[r], nrm);
                    RTCRay ray{};
                    ray.org_x = float(q.x + nrm.x * 1e-3);
                    ray.org_y = float(q.y + nrm.y * 1e-3);
                    ray.org_z = float(q.z + nrm.z * 1e-3);
                    ray.dir_x = float(d.x), ray.dir_y = float(d.y), ray.dir_z = float(d.z);
                    ray.tnear = 1e-3f;
                    ray.tfar = float(p.max_distance);
                    ray.mask = unsigned(-1);
                    rtcInitIntersectContext(&ctx);
                    rtcOccluded1(scene, &ctx, &ray);
                    if (ray.tfar >= 0) ++open;  // tfar becomes -inf when occluded
                }
                const int i = int(std::floor(q.x / p.cell)), j = int(std::floor(q.y / p.cell)),
                          k = int(std::floor(q.z / p.cell));
                per_tri[t].push_back({VisibilityGrid::key(i, j, k), float(open) / dirs.size()});
            }
    });
    std::unordered_map<long long, std::pair<double, int>> acc;
    for (const auto& v : per_tri)
        for (const Sample& s : v) {
            auto& a = acc[s.key];
            a.first += s.value;
            ++a.second;
        }
    for (auto& [k, a] : acc) grid.values[k] = float(a.first / a.second);
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    return grid;
}

}  // namespace fab::cleancolor
