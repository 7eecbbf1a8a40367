// ImproveDesign (thesis 2.2.3.1, Algorithm 3): N rounds of GrowParts then ShrinkParts + Slide,
// keeping the design of smallest wastage met, for a fixed docking order.
#pragma once
#include "furniture/explorer.h"

namespace fab::furniture {

DesignState improve_design(Explorer& ex, const DesignState& start);

}  // namespace fab::furniture
