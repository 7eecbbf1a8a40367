#include "mechanism/sweep.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>

namespace fab::mechanism {

std::vector<Pose> relative_track(const Simulation& sim, int i, int j) {
    std::vector<Pose> out;
    out.reserve(sim.frames.size());
    for (const Frame& f : sim.frames)
        out.push_back(i == kBackground ? f.poses[j] : relative(f.poses[i], f.poses[j]));
    return out;
}

double shape_radius(const Paths& p) {
    double r = 0;
    for (const Path& ring : p)
        for (Vec2 v : ring) r = std::max(r, norm(v));
    return r;
}

std::vector<Pose> densify(const std::vector<Pose>& track, double r, double max_step) {
    std::vector<Pose> out;
    if (track.empty()) return out;
    out.push_back(track[0]);
    auto moved = [&](const Pose& a, const Pose& b) {
        return distance(a.position, b.position) + std::abs(b.angle - a.angle) * r;
    };
    for (size_t t = 1; t < track.size(); ++t) {
        const Pose& a = track[t - 1];
        const Pose& b = track[t];
        int steps = std::clamp(static_cast<int>(std::ceil(moved(a, b) / max_step)), 1, 2000);
        for (int s = 1; s <= steps; ++s) {
            double u = static_cast<double>(s) / steps;
            Pose p{a.position * (1 - u) + b.position * u, a.angle * (1 - u) + b.angle * u};
            if (moved(out.back(), p) < 0.02) continue;
            out.push_back(p);
        }
    }
    return out;
}

std::vector<Pose> distinct_poses(const std::vector<Pose>& poses, double r, double tol) {
    auto wrapped = [](double a) { return a - 2 * kPi * std::floor(a / (2 * kPi)); };
    auto moved = [&](const Pose& a, const Pose& b) {
        double d = std::abs(wrapped(a.angle) - wrapped(b.angle));
        return distance(a.position, b.position) + std::min(d, 2 * kPi - d) * r;
    };
    // Cells of side tol in (x, y, angle·r); a pose within tol of another lies in a neighbouring
    // cell (the angle's cell wraps round with the turn).
    const long turn = std::max(1L, static_cast<long>(std::ceil(2 * kPi * r / tol)));
    auto cell = [&](const Pose& p) {
        return std::array<long, 3>{
            static_cast<long>(std::floor(p.position.x / tol)),
            static_cast<long>(std::floor(p.position.y / tol)),
            static_cast<long>(std::floor(wrapped(p.angle) * r / tol)) % turn};
    };
    std::map<std::array<long, 3>, std::vector<int>> cells;
    std::vector<Pose> out;
    for (const Pose& p : poses) {
        const auto c = cell(p);
        bool seen = false;
        for (long dx = -1; dx <= 1 && !seen; ++dx)
            for (long dy = -1; dy <= 1 && !seen; ++dy)
                for (long da = -1; da <= 1 && !seen; ++da) {
                    auto it = cells.find({c[0] + dx, c[1] + dy, (c[2] + da + turn) % turn});
                    if (it == cells.end()) continue;
                    for (int k : it->second)
                        if (moved(out[k], p) < tol) seen = true;
                }
        if (seen) continue;
        cells[c].push_back(static_cast<int>(out.size()));
        out.push_back(p);
    }
    return out;
}

namespace {

bool boxes_meet(const Bounds2& a, const Bounds2& b) {
    return !a.empty() && !b.empty() && a.min.x <= b.max.x && b.min.x <= a.max.x &&
           a.min.y <= b.max.y && b.min.y <= a.max.y;
}

// The shape (radius r about its origin) placed with its origin at c can reach the box.
bool near(Vec2 c, double r, const Bounds2& b) {
    return c.x + r >= b.min.x && c.x - r <= b.max.x && c.y + r >= b.min.y && c.y - r <= b.max.y;
}

}  // namespace

Paths subtract_sweep(Paths target, const Paths& shape, const std::vector<Pose>& poses) {
    if (target.empty() || shape.empty()) return target;
    const double r = shape_radius(shape);
    Bounds2 tb = bounds(target);
    Paths batch;
    int in_batch = 0;
    auto flush = [&] {
        if (batch.empty()) return;
        target = difference(target, batch);
        batch.clear();
        in_batch = 0;
        tb = bounds(target);
    };
    for (const Pose& p : poses) {
        if (!near(p.position, r, tb)) continue;
        Paths copy = transformed(shape, p);
        if (!boxes_meet(bounds(copy), tb)) continue;
        batch.insert(batch.end(), copy.begin(), copy.end());
        if (++in_batch == 4) flush();
        if (target.empty()) return target;
    }
    flush();
    return target;
}

bool sweep_overlaps(const Paths& target, const Paths& shape, const std::vector<Pose>& poses,
                    double min_area) {
    if (target.empty() || shape.empty()) return false;
    const double r = shape_radius(shape);
    const Bounds2 tb = bounds(target);
    for (const Pose& p : poses) {
        if (!near(p.position, r, tb)) continue;
        Paths copy = transformed(shape, p);
        if (!boxes_meet(bounds(copy), tb)) continue;
        if (area(intersection(target, copy)) > min_area) return true;
    }
    return false;
}

namespace {

// Sutherland–Hodgman against each side of the box: on a convex window it keeps every ring's
// winding number at each point inside, so the nonzero union within the box is unchanged.
Path clip_ring(Path ring, const Bounds2& box) {
    auto pass = [&](auto inside, auto cut) {
        Path out;
        for (size_t k = 0; k < ring.size(); ++k) {
            const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
            if (inside(a)) out.push_back(a);
            if (inside(a) != inside(b)) out.push_back(cut(a, b));
        }
        ring.swap(out);
    };
    auto at_x = [](double x) {
        return [x](Vec2 a, Vec2 b) { return Vec2{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
    };
    auto at_y = [](double y) {
        return [y](Vec2 a, Vec2 b) { return Vec2{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
    };
    pass([&](Vec2 v) { return v.x >= box.min.x; }, at_x(box.min.x));
    pass([&](Vec2 v) { return v.x <= box.max.x; }, at_x(box.max.x));
    pass([&](Vec2 v) { return v.y >= box.min.y; }, at_y(box.min.y));
    pass([&](Vec2 v) { return v.y <= box.max.y; }, at_y(box.max.y));
    return ring;
}

Paths clipped(Paths copy, const Bounds2& box) {
    const Bounds2 b = bounds(copy);
    if (b.min.x >= box.min.x && b.max.x <= box.max.x && b.min.y >= box.min.y &&
        b.max.y <= box.max.y)
        return copy;
    Paths out;
    for (Path& ring : copy) {
        Path r = clip_ring(std::move(ring), box);
        if (r.size() >= 3) out.push_back(std::move(r));
    }
    return out;
}

}  // namespace

Paths sweep_union(const Paths& shape, const std::vector<Pose>& poses, const Bounds2* clip) {
    std::vector<Paths> sets;
    for (const Pose& p : poses) {
        Paths copy = transformed(shape, p);
        if (clip) copy = clipped(std::move(copy), *clip);
        if (!copy.empty()) sets.push_back(std::move(copy));
    }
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

}  // namespace fab::mechanism
