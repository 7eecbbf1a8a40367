#include "mechanism/sweep.h"

#include <algorithm>
#include <cmath>

namespace fab::mechanism {

std::vector<Pose> relative_track(const Simulation& sim, int i, int j) {
    std::vector<Pose> out;
    out.reserve(sim.frames.size());
    for (const Frame& f : sim.frames)
        out.push_back(i == kBackground ? f.poses[j] : relative(f.poses[i], f.poses[j]));
    return out;
}

namespace {

double radius(const Paths& p) {
    double r = 0;
    for (const Path& ring : p)
        for (Vec2 v : ring) r = std::max(r, norm(v));
    return r;
}

Vec2 centre_of(const Paths& p) { return bounds(p).center(); }

}  // namespace

Paths unite_all(std::vector<Paths> sets) {
    if (sets.empty()) return {};
    while (sets.size() > 1) {
        std::vector<Paths> next;
        for (size_t k = 0; k < sets.size(); k += 4) {
            Paths group;
            for (size_t m = k; m < std::min(sets.size(), k + 4); ++m)
                group.insert(group.end(), sets[m].begin(), sets[m].end());
            next.push_back(unite(group));
        }
        sets.swap(next);
    }
    return unite(sets[0]);
}

Paths sweep(const Paths& shape, const std::vector<Pose>& track, double max_step_mm) {
    if (track.empty() || shape.empty()) return {};
    const double r = radius(shape);
    std::vector<Paths> copies;
    Pose last = track[0];
    copies.push_back(transformed(shape, last));
    for (size_t t = 1; t < track.size(); ++t) {
        const Pose& a = track[t - 1];
        const Pose& b = track[t];
        double move = distance(a.position, b.position) + std::abs(b.angle - a.angle) * r;
        int steps = std::clamp(static_cast<int>(std::ceil(move / max_step_mm)), 1, 2000);
        for (int s = 1; s <= steps; ++s) {
            double u = static_cast<double>(s) / steps;
            Pose p{a.position * (1 - u) + b.position * u, a.angle * (1 - u) + b.angle * u};
            if (distance(p.position, last.position) + std::abs(p.angle - last.angle) * r < 0.02) continue;
            copies.push_back(transformed(shape, p));
            last = p;
        }
    }
    return unite_all(std::move(copies));
}

bool may_meet(const Paths& fixed, const Paths& moving, const std::vector<Pose>& track, double margin) {
    Bounds2 bf = bounds(fixed);
    Vec2 cf = bf.center();
    double rf = norm(bf.size()) * 0.5;
    Vec2 cm = centre_of(moving);
    double rm = norm(bounds(moving).size()) * 0.5;
    for (const Pose& p : track)
        if (distance(apply(p, cm), cf) <= rf + rm + margin) return true;
    // Between frames a fast part could pass through: also test the midpoints.
    for (size_t t = 1; t < track.size(); ++t) {
        Vec2 mid = (apply(track[t - 1], cm) + apply(track[t], cm)) * 0.5;
        if (distance(mid, cf) <= rf + rm + margin + distance(apply(track[t - 1], cm), apply(track[t], cm)))
            return true;
    }
    return false;
}

}  // namespace fab::mechanism
