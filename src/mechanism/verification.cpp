#include "mechanism/verification.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "mechanism/region_overlap.h"
#include "mechanism/sweep.h"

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
        for (int j = i + 1; j < n; ++j) {
            // The chassis (large sections, many slabs) is always the frame of reference: only
            // the moving part's slabs get dilated for the in-between test.
            if (solids[j].part < 0)
                pairs.push_back({j, i});
            else
                pairs.push_back({i, j});
        }
    std::vector<Collision> worst(pairs.size());
    std::vector<char> hit(pairs.size(), 0);
    const int stride = std::max(1, params.frame_stride);
    // Pair (i, j) is checked in i's frame: j at its pose relative to i, every frame (and the
    // in-between poses, linearly interpolated as for carving, sweep.h). `frame_of` maps a checked
    // pose back to the frame it follows, for the report.
    std::vector<long> checked(pairs.size(), 0);
    tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
        const int i = pairs[k].first,
                  j = pairs[k].second;  // not a binding: clang < 16 cannot capture one
        const auto& A = solids[i].slabs;
        const auto& B = solids[j].slabs;
        const int pi = solids[i].part < 0 ? kBackground : solids[i].part;
        const int pj = solids[j].part < 0 ? kBackground : solids[j].part;
        std::vector<Pose> track;
        std::vector<int> frame_of;
        for (size_t t = 0; t < sim.frames.size(); t += stride) {
            const Frame& f = sim.frames[t];
            const Pose wi = pi == kBackground ? Pose{} : f.poses[pi],
                       wj = pj == kBackground ? Pose{} : f.poses[pj];
            track.push_back(relative(wi, wj));
            frame_of.push_back(static_cast<int>(t));
        }
        double r = 0;
        for (const Circle& c : circles[j]) r = std::max(r, norm(c.c) + c.r);
        auto moved = [&](const Pose& p, const Pose& q) {
            return distance(p.position, q.position) + std::abs(q.angle - p.angle) * r;
        };
        // In-between poses move every point of j by at most d from the frame before them, so a
        // slab pair needs them only where j's slab dilated by d meets i's slab at that frame.
        double d = 0;
        for (size_t t = 0; t + 1 < track.size(); ++t)
            d = std::max(d, moved(track[t], track[t + 1]));
        const bool between = params.max_step > 0 && d > params.max_step;
        std::vector<Paths> dilated(B.size());
        auto test = [&](size_t a, size_t b, const Pose& pb, int frame, double z0, double z1) {
            ++checked[k];
            const Paths moved = transformed(B[b].section, pb);
            if (!may_overlap(A[a].section, moved)) return;
            double ar = area(intersection(A[a].section, moved));
            if (ar > params.area_tolerance && ar > worst[k].area) {
                hit[k] = 1;
                worst[k] = {solids[i].name, solids[j].name, frame, 0.5 * (z0 + z1), ar};
            }
        };
        for (size_t t = 0; t < track.size(); ++t) {
            const Pose pb = track[t];
            std::vector<Pose> seg;
            if (between && t + 1 < track.size())
                seg = densify({track[t], track[t + 1]}, r, params.max_step);
            for (size_t a = 0; a < A.size(); ++a) {
                if (A[a].section.empty()) continue;
                for (size_t b = 0; b < B.size(); ++b) {
                    if (B[b].section.empty()) continue;
                    double z0 = std::max(A[a].z0, B[b].z0), z1 = std::min(A[a].z1, B[b].z1);
                    if (z1 - z0 < 1e-6) continue;
                    Vec2 cb = apply(pb, circles[j][b].c);
                    const double gap =
                        distance(circles[i][a].c, cb) - circles[i][a].r - circles[j][b].r;
                    if (gap <= 0) test(a, b, pb, frame_of[t], z0, z1);
                    if (seg.size() <= 2 || gap > d) continue;
                    if (dilated[b].empty()) dilated[b] = offset(B[b].section, d, JoinType::Miter);
                    const Paths reach = transformed(dilated[b], pb);
                    if (!may_overlap(A[a].section, reach) ||
                        area(intersection(A[a].section, reach)) <= 0)
                        continue;
                    for (size_t s2 = 1; s2 + 1 < seg.size(); ++s2)
                        test(a, b, seg[s2], frame_of[t], z0, z1);
                }
            }
        }
    });
    for (long c : checked) out.poses_checked += c;
    for (size_t k = 0; k < pairs.size(); ++k)
        if (hit[k]) {
            ++out.collisions;
            out.examples.push_back(worst[k]);
        }
    out.frames_checked = static_cast<int>((sim.frames.size() + stride - 1) / stride);
    return out;
}

}  // namespace fab::mechanism
