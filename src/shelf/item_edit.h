// Moving or resizing an item of a synthesised shelf with the topology kept (thesis 3.2.1: "once
// the furniture has been synthesized, she can move the boxes and preserve the same topology"):
// the item rides on the plank that holds it, the other planks follow by Algorithm 9.
#pragma once
#include <string>

#include "shelf/edit.h"

namespace fab::shelf {

struct ItemEdit {
    int item = 0;
    int axis = 0;         // 0 x, 1 y, 2 z
    double delta = 0;     // mm
    bool resize = false;  // false: the box moves by delta; true: its max face moves by delta
};

// "NAME.AXIS=DELTA" or "#N.AXIS=DELTA" (N-th item, from 0) with AXIS x, y or z; throws
// InputError naming `option` on a malformed text or an unknown item.
ItemEdit parse_item_edit(const std::string& text, const Shelf& s, bool resize,
                         const std::string& option);

// A move carries the holding plank (and so the whole shelf, by least norm) by delta; a resize
// lengthens the holding plank under a box grown past its end. The result is the largest part of
// the edit (bisected) after which the shelf with the edited box is still feasible; an edit the
// shelf cannot take at all leaves it unchanged (reached false).
EditResult edit_item(const Shelf& s, const ItemEdit& e, const DynamicParams& p = {});

}  // namespace fab::shelf
