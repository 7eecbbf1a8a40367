// Props for groups of planks that do not stand (issue 26): make_stable (synthesis.h) only adds a
// pillar under an end that has no vertical yet; a shelf whose every end already rests on a
// vertical (the grounding table's builder gives each end its own) may still have a group whose
// floor contacts are too narrow, or in one column. Then a vertical under some horizontal of that
// group, in a clear column down to the floor or onto a plank below (which joins the two groups),
// widens its support.
#pragma once
#include "shelf/plank.h"
#include "shelf/stability.h"

namespace fab::shelf {

// Adds such props, each time the one that raises the weakest group's margin most (columns every
// `step` mm along each horizontal of that group), until the shelf stands, no prop helps, or
// `max_props` are added or the work spent (one unit per column tried, plus the shelf's planks and
// joints / 40 per stability check: about 1 us each, as the search counts its work) reaches
// `budget`. Returns the props added; the shelf's constraints are not renewed.
int prop_weak_groups(Shelf& s, const StabilityParams& p, long budget, long* spent,
                     int max_props = 20, double step = 20);

}  // namespace fab::shelf
