#include "furniture/improve_design.h"

#include "furniture/grow_parts.h"
#include "furniture/shrink_parts.h"

namespace fab::furniture {

DesignState improve_design(Explorer& ex, const DesignState& start) {
    DesignState best = start, current = start;
    for (int it = 0; it < ex.params.improve_iterations && !ex.deadline.passed(); ++it) {
        grow_parts(ex, best, current);
        std::vector<double> xs = shrink_parts(ex, best);
        if (xs == best.x) break;  // no locking chain can be broken
        current = {xs, ex.slide(best.layout, xs)};
        if (!current.layout.ok) current = {xs, ex.dock(xs)};
        if (current.wastage() < best.wastage() - 1e-12) best = current;
    }
    return best;
}

}  // namespace fab::furniture
