#include "slicer/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fab::slicer {

namespace {

constexpr double kRelativeTie = 1e-9;

double squared(Vec2 a, Vec2 b) {
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

}  // namespace

PointGrid::PointGrid(const std::vector<Vec2>& points)
    : points_(points), alive_(points.size(), 1), alive_count_(points.size()) {
    if (points_.empty()) return;
    Vec2 lo = points_[0], hi = points_[0];
    for (const Vec2& p : points_) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    double w = hi.x - lo.x, h = hi.y - lo.y, n = double(points_.size());
    cell_ = std::max({std::sqrt(w * h / n), std::max(w, h) / n, 1e-6});
    nx_ = std::min(long(w / cell_) + 1, long(points_.size()) + 1);
    ny_ = std::min(long(h / cell_) + 1, long(points_.size()) + 1);
    origin_ = lo;
    size_t cells = size_t(nx_ * ny_);
    cell_start_.assign(cells + 1, 0);
    std::vector<size_t> cell_index(points_.size());
    for (size_t k = 0; k < points_.size(); ++k)
        ++cell_start_[(cell_index[k] = cell_of(points_[k])) + 1];
    for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_alive_.resize(cells);
    for (size_t c = 0; c < cells; ++c) cell_alive_[c] = cell_start_[c + 1] - cell_start_[c];
    cell_points_.resize(points_.size());
    std::vector<size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (size_t k = 0; k < points_.size(); ++k) cell_points_[fill[cell_index[k]]++] = k;
}

size_t PointGrid::cell_of(Vec2 p) const {
    long i = std::clamp(long(std::floor((p.x - origin_.x) / cell_)), 0L, nx_ - 1);
    long j = std::clamp(long(std::floor((p.y - origin_.y) / cell_)), 0L, ny_ - 1);
    return size_t(j * nx_ + i);
}

void PointGrid::remove(size_t point) {
    if (!alive_[point]) return;
    alive_[point] = 0;
    --cell_alive_[cell_of(points_[point])];
    --alive_count_;
}

void PointGrid::scan_cell(size_t cell, Vec2 q, std::vector<std::pair<double, size_t>>& found,
                          double& best) const {
    if (cell_alive_[cell] == 0) return;
    for (size_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        size_t p = cell_points_[k];
        if (!alive_[p]) continue;
        double d = squared(points_[p], q);
        if (d <= best * (1 + kRelativeTie)) found.push_back({d, p});
        best = std::min(best, d);
    }
}

void PointGrid::nearest_candidates(Vec2 q, std::vector<size_t>& out) const {
    out.clear();
    if (empty()) return;
    size_t c = cell_of(q);
    long ci = long(c) % nx_, cj = long(c) / nx_;
    std::vector<std::pair<double, size_t>> found;
    double best = std::numeric_limits<double>::max();
    long rings = std::max({ci, nx_ - 1 - ci, cj, ny_ - 1 - cj});
    for (long r = 0; r <= rings; ++r) {
        // cells at Chebyshev distance r; the points beyond are at least r cells away
        for (long j = std::max(cj - r, 0L); j <= std::min(cj + r, ny_ - 1); ++j) {
            bool edge_row = j == cj - r || j == cj + r;
            long step = edge_row ? 1 : 2 * r;
            for (long i = ci - r; i <= ci + r; i += std::max(step, 1L))
                if (i >= 0 && i < nx_) scan_cell(size_t(j * nx_ + i), q, found, best);
        }
        double reach = double(r) * cell_;
        if (best * (1 + kRelativeTie) < reach * reach) break;
    }
    for (auto [d, p] : found)
        if (d <= best * (1 + kRelativeTie)) out.push_back(p);
}

}  // namespace fab::slicer
