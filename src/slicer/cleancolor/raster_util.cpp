#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

void stamp_segment(Bitmap& image, Vec2 a, Vec2 b, double width, std::uint8_t value) {
    for_each_pixel_near_segment(image.frame, a, b, width,
                                [&](int i, int j) { image.at(i, j) = value; });
}

GridFrame frame_on_lattice(const Bounds2& box, const GridFrame& lattice) {
    Bounds2 b = box;
    if (b.empty()) b.add(lattice.center(0, 0));
    const double res = lattice.pixel;
    GridFrame f;
    f.pixel = res;
    const int i0 = int(std::floor((b.min.x - lattice.origin.x) / res)) - 2;
    const int j0 = int(std::floor((b.min.y - lattice.origin.y) / res)) - 2;
    f.origin = {lattice.origin.x + i0 * res, lattice.origin.y + j0 * res};
    f.width = int(std::ceil((b.max.x - f.origin.x) / res)) + 2;
    f.height = int(std::ceil((b.max.y - f.origin.y) / res)) + 2;
    return f;
}

}  // namespace fab::cleancolor
