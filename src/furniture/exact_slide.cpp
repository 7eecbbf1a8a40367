#include "furniture/exact_slide.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/progress.h"

namespace fab::furniture {

namespace {

bool boxes_overlap(const Bounds2& a, const Bounds2& b) {
    return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

}  // namespace

double slide_exact(const NestInstance& inst, NestResult& r, const ExactSlideParams& params) {
    Stopwatch sw;
    const int n = int(r.placements.size());
    const double H = inst.strip_height;
    std::vector<Path> shape(n);
    std::vector<Bounds2> box(n);
    std::vector<double> part_area(n);
    for (int i = 0; i < n; ++i) {
        shape[i] = placed_shape(inst, r.placements[i]);
        box[i] = bounds(shape[i]);
        part_area[i] = std::abs(signed_area(shape[i]));
    }
    // Copy i moved by d: inside the strip's height and left of nothing, and overlapping no other
    // copy by more than a sliver far below the validation's tolerance. The polygon is built as
    // the validation builds it, so what passes here passes there.
    auto free_at = [&](int i, Vec2 d, Path& moved, Bounds2& b) {
        NestPlacement p = r.placements[i];
        p.translation = p.translation + d;
        moved = placed_shape(inst, p);
        b = bounds(moved);
        if (b.min.x < 0 || b.min.y < 0 || b.max.y > H) return false;
        for (int j = 0; j < n; ++j) {
            if (j == i || !boxes_overlap(b, box[j])) continue;
            const double overlap = std::abs(area(intersection({moved}, {shape[j]})));
            if (overlap > 1e-9 * std::min(part_area[i], part_area[j])) return false;
        }
        return true;
    };
    auto slide = [&](int i, Vec2 dir) {
        const double wall = dir.x != 0 ? box[i].min.x : box[i].min.y;
        double hi = std::min(params.reach * r.pixel, wall), lo = 0;
        if (hi <= 0) return;
        Path moved, best_moved;
        Bounds2 b, best_box;
        if (free_at(i, dir * hi, moved, b)) {
            lo = hi, best_moved = std::move(moved), best_box = b;
        } else {
            for (int k = 0; k < params.bisections; ++k) {
                const double mid = 0.5 * (lo + hi);
                if (free_at(i, dir * mid, moved, b))
                    lo = mid, best_moved = std::move(moved), best_box = b;
                else
                    hi = mid;
            }
        }
        if (lo <= 0) return;
        r.placements[i].translation = r.placements[i].translation + dir * lo;
        shape[i] = std::move(best_moved);
        box[i] = best_box;
    };
    const double before = r.length;
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (int round = 0; round < params.rounds && sw.seconds() < params.seconds; ++round) {
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return box[a].min.x < box[b].min.x; });
        for (int i : order) slide(i, {-1, 0});
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return box[a].min.y < box[b].min.y; });
        for (int i : order) slide(i, {0, -1});
    }
    double length = 0;
    for (int i = 0; i < n; ++i) length = std::max(length, box[i].max.x);
    r.length = length;
    r.density = inst.item_area() / (length * H);
    return before - length;
}

}  // namespace fab::furniture
