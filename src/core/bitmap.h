// Raster images over a millimetre frame: rasterisation of polygons (pixel-centre rule), flood
// fill, connected components, exact Euclidean distance transform, marching-squares contours.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/polygon.h"

namespace fab {

// Pixel (i, j) covers [origin + (i, j)*pixel, origin + (i+1, j+1)*pixel); j grows with y.
struct GridFrame {
    Vec2 origin;
    double pixel = 1.0;  // mm per pixel
    int width = 0, height = 0;

    Vec2 center(int i, int j) const {
        return {origin.x + (i + 0.5) * pixel, origin.y + (j + 0.5) * pixel};
    }
    // Pixel containing a point (may be outside the grid). Inline: raster loops call them per
    // sample.
    int col(double x) const { return int(std::floor((x - origin.x) / pixel)); }
    int row(double y) const { return int(std::floor((y - origin.y) / pixel)); }
    bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
    // A frame covering `b` with `margin` pixels of border on each side.
    static GridFrame covering(const Bounds2& b, double pixel, int margin = 1);
};

// False when a `cols` x `rows` raster is beyond any real job, a symptom of absurd input (a 1e300
// mm part): 2^30 pixels or more on a side, over 2^31 in all (2 GiB per byte layer), or NaN.
// Callers throw GeometryRangeError saying what was to be rasterised.
bool raster_size_ok(double cols, double rows);

template <class T>
struct Grid {
    GridFrame frame;
    std::vector<T> data;

    Grid() = default;
    explicit Grid(const GridFrame& f, T fill = T{})
        : frame(f), data(size_t(f.width) * f.height, fill) {}
    int width() const { return frame.width; }
    int height() const { return frame.height; }
    T& at(int i, int j) { return data[size_t(j) * frame.width + i]; }
    const T& at(int i, int j) const { return data[size_t(j) * frame.width + i]; }
    T get(int i, int j, T outside = T{}) const { return frame.inside(i, j) ? at(i, j) : outside; }
};

using Bitmap = Grid<std::uint8_t>;
using FloatGrid = Grid<float>;
using LabelGrid = Grid<int>;

// Sets every pixel whose centre lies inside `shape` to `value`.
// The pixels rasterize_into sets, as runs [first, last] of columns per row of the frame (for
// tests of a few pixels of a large shape without filling an image).
using RasterRuns = std::vector<std::vector<std::pair<int, int>>>;
RasterRuns raster_runs(const GridFrame& frame, const Paths& shape,
                       FillRule fill = FillRule::NonZero);
bool in_runs(const RasterRuns& runs, int i, int j);

void rasterize_into(Bitmap& image, const Paths& shape, std::uint8_t value = 1,
                    FillRule fill = FillRule::NonZero);
Bitmap rasterize(const Paths& shape, const GridFrame& frame, FillRule fill = FillRule::NonZero);

// 4-connected flood fill from (i, j) over pixels equal to the seed's value; returns the count.
long flood_fill(Bitmap& image, int i, int j, std::uint8_t new_value);

// Labels of connected components of non-zero pixels (0 = background, labels 1..count).
struct Components {
    LabelGrid labels;
    int count = 0;
};
Components connected_components(const Bitmap& image, bool eight_connected = false);

// Euclidean distance (in mm) from every pixel centre to the nearest non-zero pixel centre
// (Felzenszwalb & Huttenlocher's exact linear-time algorithm). Empty mask: +infinity.
FloatGrid distance_transform(const Bitmap& mask);
// Signed distance: negative inside the mask, positive outside (distance to the other set).
FloatGrid signed_distance(const Bitmap& mask);

// Marching squares: closed rings around the region value >= iso (outers CCW, holes CW),
// vertices interpolated linearly between pixel centres. Outside the grid counts as below iso.
Paths contour(const FloatGrid& values, float iso);
Paths contour(const Bitmap& mask);  // iso 0.5 on a 0/1 mask

// 3x3 box smoothing (borders clamp).
FloatGrid box_smooth(const FloatGrid& g);

// Colour images and PNG.
struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
};
struct Image {
    int width = 0, height = 0;
    std::vector<Rgb> pixels;  // row 0 is the TOP row of the picture
    Image() = default;
    Image(int w, int h, Rgb fill = {255, 255, 255})
        : width(w), height(h), pixels(size_t(w) * h, fill) {}
    Rgb& at(int x, int y) { return pixels[size_t(y) * width + x]; }
    void set(int x, int y, Rgb c) {
        if (x >= 0 && y >= 0 && x < width && y < height) at(x, y) = c;
    }
    void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
    void fill_polygon(const Paths& p, double scale, Vec2 origin, Rgb c);  // y flipped
};
std::string encode_png(const Image& image);
void write_png(const std::string& path, const Image& image);  // atomic
// Grey-scale picture of a grid: values mapped from [lo, hi] to [white, black].
Image grid_image(const FloatGrid& g, float lo, float hi);

}  // namespace fab
