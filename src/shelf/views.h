// views.png: the shelf seen from the front, the side, the top and in perspective, with its items
// (blue) and avoid zones (red).
#pragma once
#include "core/bitmap.h"
#include "shelf/plank.h"

namespace fab::shelf {

Image render_views(const Shelf& s, int panel_size = 400);

}  // namespace fab::shelf
