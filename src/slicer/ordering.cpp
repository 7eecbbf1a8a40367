#include "slicer/ordering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>

#include "slicer/point_grid.h"

namespace fab::slicer {

namespace {

size_t nearest_vertex(const Path& p, Vec2 q) {
    size_t best = 0;
    double bd = std::numeric_limits<double>::max();
    for (size_t k = 0; k < p.size(); ++k) {
        double d = (p[k].x - q.x) * (p[k].x - q.x) + (p[k].y - q.y) * (p[k].y - q.y);
        if (d < bd) bd = d, best = k;
    }
    return best;
}

size_t rear_vertex(const Path& p) {
    size_t best = 0;
    for (size_t k = 1; k < p.size(); ++k)
        if (p[k].y > p[best].y + 1e-9 ||
            (std::abs(p[k].y - p[best].y) <= 1e-9 && p[k].x < p[best].x))
            best = k;
    return best;
}

std::uint64_t mix(std::uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    return x ^ (x >> 33);
}

// The previous layer's seams in cells of kSeamReach: a loop looks only at the seams near its
// vertices (all seams against all loops was quadratic in the loops of a layer).
constexpr double kSeamReach =
    2.0;  // mm; farther from every seam below, the loop starts at the rear

struct SeamIndex {
    std::unordered_map<std::uint64_t, std::vector<size_t>> cells;
    std::vector<double> nearest_squared;  // per seam, scratch of one loop
    std::vector<size_t> nearest_vertex;
    std::vector<size_t> touched;
};

std::uint64_t seam_cell(Vec2 p, long di = 0, long dj = 0) {
    auto i = std::int64_t(std::floor(p.x / (1.25 * kSeamReach))) + di;
    auto j = std::int64_t(std::floor(p.y / (1.25 * kSeamReach))) + dj;
    return (std::uint64_t(i) << 32) ^ (std::uint64_t(j) & 0xffffffffULL);
}

SeamIndex index_seams(const std::vector<Vec2>& seams) {
    SeamIndex ix;
    for (size_t k = 0; k < seams.size(); ++k) ix.cells[seam_cell(seams[k])].push_back(k);
    ix.nearest_squared.assign(seams.size(), std::numeric_limits<double>::max());
    ix.nearest_vertex.assign(seams.size(), 0);
    return ix;
}

// The previous seam closest to the loop (the first of equals), then the loop vertex closest to
// it; the rear vertex when no seam is within kSeamReach.
size_t aligned_seam_vertex(const Path& p, const std::vector<Vec2>& previous, SeamIndex& ix) {
    if (previous.empty()) return rear_vertex(p);
    ix.touched.clear();
    for (size_t k = 0; k < p.size(); ++k)
        for (long di = -1; di <= 1; ++di)
            for (long dj = -1; dj <= 1; ++dj) {
                auto it = ix.cells.find(seam_cell(p[k], di, dj));
                if (it == ix.cells.end()) continue;
                for (size_t q : it->second) {
                    double d = (p[k].x - previous[q].x) * (p[k].x - previous[q].x) +
                               (p[k].y - previous[q].y) * (p[k].y - previous[q].y);
                    if (ix.nearest_squared[q] == std::numeric_limits<double>::max())
                        ix.touched.push_back(q);
                    if (d < ix.nearest_squared[q])
                        ix.nearest_squared[q] = d, ix.nearest_vertex[q] = k;
                }
            }
    std::sort(ix.touched.begin(), ix.touched.end());
    double bd = std::numeric_limits<double>::max();
    size_t target = 0;
    for (size_t q : ix.touched) {
        double d = distance(p[ix.nearest_vertex[q]], previous[q]);
        if (d < bd) bd = d, target = q;
        ix.nearest_squared[q] = std::numeric_limits<double>::max();
    }
    return bd < kSeamReach ? nearest_vertex(p, previous[target]) : rear_vertex(p);
}

size_t seam_vertex(const ExtrusionPath& loop, const PrintSettings& s, const OrderState& st,
                   SeamIndex& seams, int layer_index, size_t loop_index) {
    const Path& p = loop.polyline;
    switch (s.seam_position) {
        case SeamPosition::Nearest:
            return nearest_vertex(p, st.position);
        case SeamPosition::Rear:
            return rear_vertex(p);
        case SeamPosition::Random:
            return size_t(mix(std::uint64_t(layer_index) * 1000003ULL + loop_index) % p.size());
        case SeamPosition::Aligned:
        default:
            return aligned_seam_vertex(p, st.previous_seams, seams);
    }
}

void rotate_to(ExtrusionPath& loop, size_t k) {
    std::rotate(loop.polyline.begin(), loop.polyline.begin() + long(k), loop.polyline.end());
}

Vec2 end_point(const ExtrusionPath& e) {
    return e.closed ? e.polyline.front() : e.polyline.back();
}

// Below this many candidates a plain scan is faster than building a grid (both choose alike).
constexpr size_t kGridFrom = 24;

// The candidate of least (distance, index): the scan's choice, from the grid's near-ties.
size_t least_of(const std::vector<size_t>& candidates, const std::vector<Vec2>& points, Vec2 q) {
    size_t best = candidates.front();
    double bd = distance(q, points[best]);
    for (size_t c : candidates) {
        double d = distance(q, points[c]);
        if (d < bd || (d == bd && c < best)) bd = d, best = c;
    }
    return best;
}

// Nearest-neighbour chaining of open paths (reversed when entered from the end): path k has
// end points 2k (front) and 2k + 1 (back, open paths only); the nearest wins, the lower
// index among equals.
void chain_open(std::vector<ExtrusionPath>& paths, Vec2& pos, std::vector<ExtrusionPath>& out) {
    std::vector<Vec2> ends;
    for (const ExtrusionPath& e : paths) {
        ends.push_back(e.polyline.front());
        ends.push_back(e.closed ? e.polyline.front() : e.polyline.back());
    }
    std::vector<char> used(ends.size(), 0);
    for (size_t k = 0; k < paths.size(); ++k) used[2 * k + 1] = paths[k].closed;
    bool grid_search = paths.size() >= kGridFrom;
    PointGrid grid(grid_search ? ends : std::vector<Vec2>{});
    for (size_t k = 0; k < ends.size(); ++k)
        if (grid_search && used[k]) grid.remove(k);
    std::vector<size_t> candidates;
    for (size_t n = 0; n < paths.size(); ++n) {
        if (grid_search) {
            grid.nearest_candidates(pos, candidates);
        } else {
            candidates.clear();
            for (size_t k = 0; k < ends.size(); ++k)
                if (!used[k]) candidates.push_back(k);
        }
        size_t best = least_of(candidates, ends, pos);
        for (size_t end : {best & ~size_t(1), best | 1}) {
            used[end] = 1;
            if (grid_search) grid.remove(end);
        }
        ExtrusionPath e = std::move(paths[best / 2]);
        if (best & 1) std::reverse(e.polyline.begin(), e.polyline.end());
        pos = end_point(e);
        out.push_back(std::move(e));
    }
}

// The order of the islands: each time the one whose external loops (depth 0) come nearest to
// where the nozzle is, the lower index among equals; islands without such loops last, the
// highest index first.
class IslandChooser {
  public:
    explicit IslandChooser(const std::vector<std::vector<ExtrusionPath>*>& islands)
        : islands_(islands), done_(islands.size(), 0) {
        std::vector<Vec2> points;
        for (size_t k = 0; k < islands.size(); ++k) {
            first_point_.push_back(points.size());
            for (const ExtrusionPath& e : *islands[k])
                if (e.depth == 0 && e.closed)
                    for (const Vec2& v : e.polyline) points.push_back(v), owner_.push_back(k);
        }
        first_point_.push_back(points.size());
        if (islands.size() >= kGridFrom) grid_.emplace(points);
    }

    size_t next(Vec2 pos) {
        std::vector<size_t> candidates = candidate_islands(pos);
        size_t best = candidates.empty() ? last_remaining() : candidates.front();
        double bd = std::numeric_limits<double>::max();
        for (size_t k : candidates) {
            double d = island_distance(*islands_[k], pos);
            if (d < bd || (d == bd && k < best)) bd = d, best = k;
        }
        done_[best] = 1;
        if (grid_)
            for (size_t p = first_point_[best]; p < first_point_[best + 1]; ++p) grid_->remove(p);
        return best;
    }

  private:
    static double island_distance(const std::vector<ExtrusionPath>& island, Vec2 pos) {
        double bd = std::numeric_limits<double>::max();
        for (const ExtrusionPath& e : island)
            if (e.depth == 0 && e.closed)
                bd = std::min(bd, distance(e.polyline[nearest_vertex(e.polyline, pos)], pos));
        return bd;
    }

    std::vector<size_t> candidate_islands(Vec2 pos) {
        std::vector<size_t> out;
        if (grid_) {
            std::vector<size_t> points;
            grid_->nearest_candidates(pos, points);
            for (size_t p : points) out.push_back(owner_[p]);
            std::sort(out.begin(), out.end());
            out.erase(std::unique(out.begin(), out.end()), out.end());
            return out;
        }
        for (size_t k = 0; k < islands_.size(); ++k)
            if (!done_[k] &&
                island_distance(*islands_[k], pos) < std::numeric_limits<double>::max())
                out.push_back(k);
        return out;
    }

    size_t last_remaining() const {
        size_t k = islands_.size();
        while (done_[--k]) {
        }
        return k;
    }

    const std::vector<std::vector<ExtrusionPath>*>& islands_;
    std::vector<char> done_;
    std::vector<size_t> owner_;        // island of each grid point
    std::vector<size_t> first_point_;  // grid points of island k: first_point_[k] .. [k + 1]
    std::optional<PointGrid> grid_;
};

}  // namespace

void order_layer(Layer& layer, const PrintSettings& s, OrderState& st) {
    std::map<int, std::vector<ExtrusionPath>> by_extruder;
    for (ExtrusionPath& e : layer.paths)
        if (e.polyline.size() >= 2) by_extruder[e.extruder].push_back(std::move(e));
    std::vector<int> extruders;
    if (by_extruder.count(st.extruder)) extruders.push_back(st.extruder);
    for (auto& [e, v] : by_extruder)
        if (e != st.extruder) extruders.push_back(e);
    std::vector<ExtrusionPath> out;
    std::vector<Vec2> seams;
    SeamIndex seam_index = index_seams(st.previous_seams);
    size_t loop_counter = 0;
    for (int ex : extruders) {
        std::vector<ExtrusionPath>& paths = by_extruder[ex];
        std::vector<ExtrusionPath> skirt, support;
        std::map<int, std::vector<ExtrusionPath>> islands;
        for (ExtrusionPath& e : paths) {
            if (e.role == Role::SkirtBrim)
                skirt.push_back(std::move(e));
            else if (e.role == Role::SupportMaterial || e.role == Role::SupportMaterialInterface)
                support.push_back(std::move(e));
            else
                islands[e.island].push_back(std::move(e));
        }
        // skirt/brim in the order made (outer skirt first, brim inside out), from the nearest point
        for (ExtrusionPath& e : skirt) {
            rotate_to(e, nearest_vertex(e.polyline, st.position));
            st.position = end_point(e);
            out.push_back(std::move(e));
        }
        chain_open(support, st.position, out);
        std::vector<std::vector<ExtrusionPath>*> isl;
        for (auto& [id, v] : islands) isl.push_back(&v);
        IslandChooser chooser(isl);
        for (size_t n = 0; n < isl.size(); ++n) {
            size_t best = chooser.next(st.position);
            std::vector<ExtrusionPath> loops, fills;
            for (ExtrusionPath& e : *isl[best]) (e.closed ? loops : fills).push_back(std::move(e));
            std::stable_sort(
                loops.begin(), loops.end(), [&](const ExtrusionPath& a, const ExtrusionPath& b) {
                    if (a.depth != b.depth)
                        return s.external_perimeters_first ? a.depth < b.depth : a.depth > b.depth;
                    return perimeter(a.polyline) > perimeter(b.polyline);
                });
            auto emit_loops = [&] {
                for (ExtrusionPath& e : loops) {
                    rotate_to(e, seam_vertex(e, s, st, seam_index, layer.index, loop_counter++));
                    seams.push_back(e.polyline.front());
                    st.position = e.polyline.front();
                    out.push_back(std::move(e));
                }
            };
            if (s.infill_first) {
                chain_open(fills, st.position, out);
                emit_loops();
            } else {
                emit_loops();
                chain_open(fills, st.position, out);
            }
        }
        st.extruder = ex;
    }
    layer.paths = std::move(out);
    st.previous_seams = std::move(seams);
}

}  // namespace fab::slicer
