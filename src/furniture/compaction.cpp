#include "furniture/compaction.h"

#include <algorithm>
#include <numeric>

#include "furniture/occupancy.h"

namespace fab::furniture {

namespace {

struct Spot {
    int orientation = -1, x = 0, y = 0;
};

// The free position with the smallest right edge below `limit` (then the lowest), or none.
Spot leftmost_free(const Occupancy& occ, const PartRasters& part, int rows, int limit) {
    Spot best;
    int best_right = limit;
    for (int o = 0; o < int(part.orientations.size()); ++o) {
        const RasterPart& r = part.orientations[o];
        if (r.w == 0 || r.h > rows || r.same_as >= 0) continue;
        for (int x = 0; x + r.w < best_right; ++x) {
            bool found = false;
            for (int y = 0; y + r.h <= rows; ++y)
                if (!occ.collides(r, x, y)) {
                    best = {o, x, y}, best_right = x + r.w, found = true;
                    break;
                }
            if (found) break;
        }
    }
    return best;
}

}  // namespace

int compact_strip(Layout& l, const std::vector<PartRasters>& parts, const Board& board,
                  const CompactionParams& params) {
    if (!l.ok || l.used.size() != 1) return 0;
    const int n = int(parts.size());
    auto raster = [&](int i) -> const RasterPart& {
        return parts[i].orientations[l.parts[i].orientation];
    };
    int width = 0;
    for (int i = 0; i < n; ++i) width = std::max(width, l.parts[i].x + raster(i).w);
    Occupancy occ(width, board.h);
    for (int i = 0; i < n; ++i) occ.add(raster(i), l.parts[i].x, l.parts[i].y);
    int moved = 0;
    for (int pass = 0; pass < params.passes; ++pass) {
        std::vector<int> by_right(n);
        std::iota(by_right.begin(), by_right.end(), 0);
        std::stable_sort(by_right.begin(), by_right.end(), [&](int a, int b) {
            return l.parts[a].x + raster(a).w > l.parts[b].x + raster(b).w;
        });
        int moved_now = 0;
        for (int i : by_right) {
            Placement& p = l.parts[i];
            occ.remove(raster(i), p.x, p.y);
            Spot s = leftmost_free(occ, parts[i], board.h, p.x + raster(i).w);
            if (s.orientation >= 0)
                p.orientation = s.orientation, p.x = s.x, p.y = s.y, ++moved_now;
            occ.add(raster(i), p.x, p.y);
        }
        moved += moved_now;
        if (moved_now == 0) break;
    }
    int w = 0;
    for (int i = 0; i < n; ++i) w = std::max(w, l.parts[i].x + raster(i).w);
    l.used[0].w = w;
    return moved;
}

}  // namespace fab::furniture
