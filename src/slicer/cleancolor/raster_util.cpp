#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

void stamp_segment(Bitmap& image, Vec2 a, Vec2 b, double width, std::uint8_t value) {
    for_each_pixel_near_segment(image.frame, a, b, width,
                                [&](int i, int j) { image.at(i, j) = value; });
}

}  // namespace fab::cleancolor
