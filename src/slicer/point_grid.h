// Nearest-point queries over a set of points that shrinks as they are used, on a uniform grid of
// about one point per cell. order_layer chains islands and open paths nearest first this way;
// scanning every remaining point made it quadratic in the number of islands and paths.
#pragma once
#include <cstddef>
#include <vector>

#include "core/vec.h"

namespace fab::slicer {

class PointGrid {
  public:
    explicit PointGrid(const std::vector<Vec2>& points);

    void remove(size_t point);
    bool empty() const { return alive_count_ == 0; }

    // The remaining points whose squared distance to q is within a relative 1e-9 of the
    // smallest (so that callers can break ties and rounding by their own exact rule), in no
    // particular order; none when the grid is empty.
    void nearest_candidates(Vec2 q, std::vector<size_t>& out) const;

  private:
    size_t cell_of(Vec2 p) const;
    void scan_cell(size_t cell, Vec2 q, std::vector<std::pair<double, size_t>>& found,
                   double& best) const;

    std::vector<Vec2> points_;
    std::vector<char> alive_;
    std::vector<size_t> cell_start_;   // points of cell c: cell_points_[cell_start_[c] ..]
    std::vector<size_t> cell_points_;  // point indices sorted by cell
    std::vector<size_t> cell_alive_;   // remaining points per cell
    size_t alive_count_ = 0;
    Vec2 origin_;
    double cell_ = 1;
    long nx_ = 1, ny_ = 1;
};

}  // namespace fab::slicer
