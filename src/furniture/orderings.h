// ExploreOrderings (thesis 2.2.3.2): a stochastic search over docking orders. Starting from a
// random order, two parts are swapped, the layout recomputed by docking, and the swap kept when
// wastage drops; |D|^2 iterations, |D| the number of parts.
#pragma once
#include <vector>

#include "furniture/deadline.h"
#include "furniture/docking.h"
#include "furniture/random.h"

namespace fab::furniture {

struct OrderingsParams {
    int iterations = -1;       // -1: |D|^2
    bool random_start = true;  // start from a random permutation of `start`
    bool accept_equal = false;
    Deadline deadline;  // no swap is tried after it
};

struct OrderedLayout {
    std::vector<int> order;
    Layout layout;
};

OrderedLayout explore_orderings(const std::vector<PartRasters>& parts, std::vector<int> start,
                                const std::vector<Board>& boards, const DockingParams& docking,
                                const OrderingsParams& params, Rng& rng);

std::vector<int> identity_order(int n);
void shuffle(std::vector<int>& v, Rng& rng);

}  // namespace fab::furniture
