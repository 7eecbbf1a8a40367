// A final compaction of a strip layout (used by `fabsynth nest`): docking only reaches spaces
// visible from the right or the top, so holes left behind parts stay empty. Here the parts that
// end furthest right are taken out one at a time and put back, in any allowed orientation, at the
// free position of the exact pixel grid whose right edge is smallest (then lowest), when that
// shortens them; passes repeat while the layout gets shorter.
#pragma once
#include <vector>

#include "furniture/layout.h"

namespace fab::furniture {

struct CompactionParams {
    int passes = 20;
};

// Single-board layouts; the board's height is fixed. Returns the number of parts moved.
int compact_strip(Layout& l, const std::vector<PartRasters>& parts, const Board& board,
                  const CompactionParams& params = {});

}  // namespace fab::furniture
