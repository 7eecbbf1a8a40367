// Small raster helpers shared by the Clean Color stages: 8-connected segment pixels (a curve
// drawn with them blocks a 4-connected flood fill) and thick strokes into bitmaps.
#pragma once
#include <cstdint>

#include "core/bitmap.h"

namespace fab::cleancolor {

// Calls f(i, j) for the 8-connected (Bresenham) pixels from (i0, j0) to (i1, j1), both included.
template <class F>
void for_each_line_pixel(int i0, int j0, int i1, int j1, F&& f) {
    int di = i1 > i0 ? i1 - i0 : i0 - i1, dj = j1 > j0 ? j1 - j0 : j0 - j1;
    int si = i0 < i1 ? 1 : -1, sj = j0 < j1 ? 1 : -1;
    int err = di - dj;
    for (;;) {
        f(i0, j0);
        if (i0 == i1 && j0 == j1) return;
        int e2 = 2 * err;
        if (e2 > -dj) { err -= dj; i0 += si; }
        if (e2 < di) { err += di; j0 += sj; }
    }
}

// Pixels of a polyline (closed adds the last-to-first segment).
template <class F>
void for_each_path_pixel(const GridFrame& frame, const Path& p, bool closed, F&& f) {
    if (p.empty()) return;
    size_t n = p.size(), segs = closed ? n : n - 1;
    if (n == 1) f(frame.col(p[0].x), frame.row(p[0].y));
    for (size_t k = 0; k < segs; ++k) {
        Vec2 a = p[k], b = p[(k + 1) % n];
        for_each_line_pixel(frame.col(a.x), frame.row(a.y), frame.col(b.x), frame.row(b.y), f);
    }
}

// Sets to `value` every pixel whose centre lies within width/2 of segment ab.
void stamp_segment(Bitmap& image, Vec2 a, Vec2 b, double width, std::uint8_t value = 1);

}  // namespace fab::cleancolor
