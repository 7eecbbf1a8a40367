#include "furniture/grow_parts.h"

#include "furniture/change_part_size.h"
#include "furniture/orderings.h"

namespace fab::furniture {

void grow_parts(Explorer& ex, DesignState& best, DesignState& current) {
    if (!current.layout.ok) return;
    const int n_sizes = int(2 * ex.model.design().parts.size());
    const double px = ex.params.pixel;
    bool improvement = true;
    for (int pass = 0; improvement && pass < ex.params.grow_passes; ++pass) {
        improvement = false;
        std::vector<int> sizes = identity_order(n_sizes);
        shuffle(sizes, ex.rng);
        for (int s : sizes) {
            if (ex.deadline.passed()) break;
            double we = 1.0;
            DesignState e = current, best_e;
            double step = 1;
            for (int k = 0; k < ex.params.max_grow_steps && !ex.deadline.passed(); ++k) {
                SizeChange c =
                    change_part_size(ex.model, e.x, ex.free, ex.plane_size(e.layout, s), step * px);
                if (!c.ok) break;
                Layout l = ex.slide(e.layout, c.x);
                if (l.wastage() > we) l = ex.dock(c.x);
                if (l.wastage() < we) {
                    we = l.wastage();
                    e = {c.x, l};
                    best_e = e;
                    if (ex.params.accelerate && k > 0) step = std::min(step * 2, 64.0);
                } else if (step > 1) {
                    step = 1;  // overshot: go back to single pixels from the last good design
                } else {
                    break;
                }
            }
            if (best_e.layout.ok && we < current.wastage() - 1e-12) {
                current = best_e;
                improvement = true;
            }
        }
    }
    if (current.wastage() < best.wastage() - 1e-12) best = current;
}

}  // namespace fab::furniture
