// GrowParts (thesis 2.2.3.1, Algorithm 5): every part size, in random order, grows one pixel at
// a time through ChangePartSize while the slid (or, failing that, re-docked) layout wastes less.
#pragma once
#include "furniture/explorer.h"

namespace fab::furniture {

// Updates `current` (Xc, Lc) and `best` (Xb, Lb).
void grow_parts(Explorer& ex, DesignState& best, DesignState& current);

}  // namespace fab::furniture
