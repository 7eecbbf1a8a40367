#include "furniture/orderings.h"

#include <numeric>

namespace fab::furniture {

std::vector<int> identity_order(int n) {
    std::vector<int> v(n);
    std::iota(v.begin(), v.end(), 0);
    return v;
}

void shuffle(std::vector<int>& v, Rng& rng) {
    for (int i = int(v.size()) - 1; i > 0; --i) std::swap(v[i], v[rng.below(i + 1)]);
}

OrderedLayout explore_orderings(const std::vector<PartRasters>& parts, std::vector<int> start,
                                const std::vector<Board>& boards, const DockingParams& docking,
                                const OrderingsParams& params, Rng& rng) {
    OrderedLayout best;
    best.order = std::move(start);
    if (params.random_start) shuffle(best.order, rng);
    best.layout = dock(parts, best.order, boards, docking);
    const int n = int(best.order.size());
    const int iterations = params.iterations >= 0 ? params.iterations : n * n;
    if (n < 2) return best;
    for (int it = 0; it < iterations && !params.deadline.passed(); ++it) {
        std::vector<int> order = best.order;
        int a = rng.below(n), b = rng.below(n - 1);
        if (b >= a) ++b;
        std::swap(order[a], order[b]);
        Layout l = dock(parts, order, boards, docking);
        double w = l.wastage(), wb = best.layout.wastage();
        if (w < wb - 1e-12 || (params.accept_equal && w <= wb + 1e-12)) {
            best.order = std::move(order);
            best.layout = std::move(l);
        }
    }
    return best;
}

}  // namespace fab::furniture
