#include "mechanism/verification.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace fab::mechanism {

namespace {

struct Circle {
    Vec2 c;
    double r = 0;
};

Circle bounding(const Paths& p) {
    Bounds2 b = bounds(p);
    return {b.center(), 0.5 * norm(b.size())};
}

Pose pose_at(const PartSolid& s, const Frame& f) { return s.part < 0 ? Pose{} : f.poses[s.part]; }

}  // namespace

Verification verify(const std::vector<PartSolid>& solids, const Simulation& sim,
                    const VerificationParams& params) {
    Verification out;
    const int n = static_cast<int>(solids.size());
    std::vector<std::vector<Circle>> circles(n);
    for (int i = 0; i < n; ++i)
        for (const Slab& s : solids[i].slabs) circles[i].push_back(bounding(s.section));
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) pairs.push_back({i, j});
    std::vector<Collision> worst(pairs.size());
    std::vector<char> hit(pairs.size(), 0);
    const int stride = std::max(1, params.frame_stride);
    tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
        auto [i, j] = pairs[k];
        const auto& A = solids[i].slabs;
        const auto& B = solids[j].slabs;
        for (size_t t = 0; t < sim.frames.size(); t += stride) {
            Pose pa = pose_at(solids[i], sim.frames[t]), pb = pose_at(solids[j], sim.frames[t]);
            for (size_t a = 0; a < A.size(); ++a) {
                if (A[a].section.empty()) continue;
                for (size_t b = 0; b < B.size(); ++b) {
                    if (B[b].section.empty()) continue;
                    double z0 = std::max(A[a].z0, B[b].z0), z1 = std::min(A[a].z1, B[b].z1);
                    if (z1 - z0 < 1e-6) continue;
                    Vec2 ca = apply(pa, circles[i][a].c), cb = apply(pb, circles[j][b].c);
                    if (distance(ca, cb) > circles[i][a].r + circles[j][b].r) continue;
                    double ar = area(intersection(transformed(A[a].section, pa), transformed(B[b].section, pb)));
                    if (ar > params.area_tolerance && ar > worst[k].area) {
                        hit[k] = 1;
                        worst[k] = {solids[i].name, solids[j].name, static_cast<int>(t), 0.5 * (z0 + z1), ar};
                    }
                }
            }
        }
    });
    for (size_t k = 0; k < pairs.size(); ++k)
        if (hit[k]) {
            ++out.collisions;
            out.examples.push_back(worst[k]);
        }
    out.frames_checked = static_cast<int>((sim.frames.size() + stride - 1) / stride);
    return out;
}

}  // namespace fab::mechanism
