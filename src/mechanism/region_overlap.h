// A quick exact test of whether two regions (Paths, outers counter-clockwise, holes clockwise)
// may share area, for the verification's millions of pose tests: most pairs it checks are near
// each other (bounding circles meet) but apart by the clearance, which a boolean intersection
// finds out slowly. With no two boundary edges crossing or touching, the regions overlap only if
// a ring of one lies inside the other, which one vertex per ring decides.
#pragma once
#include "core/polygon.h"

namespace fab::mechanism {

// False only when a and b certainly share no area (their boundaries neither cross nor touch,
// and no ring of one lies inside the other); true means "ask the boolean".
bool may_overlap(const Paths& a, const Paths& b);

}  // namespace fab::mechanism
