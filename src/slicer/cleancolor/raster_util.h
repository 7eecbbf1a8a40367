// Small raster helpers shared by the Clean Color stages: 8-connected segment pixels (a curve
// drawn with them blocks a 4-connected flood fill) and thick strokes into bitmaps.
#pragma once
#include <algorithm>
#include <cmath>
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
        if (e2 > -dj) {
            err -= dj;
            i0 += si;
        }
        if (e2 < di) {
            err += di;
            j0 += sj;
        }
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

// Calls f(i, j, weight) for the cells an edge of the navigation grid from (ai, aj) to (bi, bj) is
// priced on: the end cell for a neighbour step, else the cells of the rounded line after the start,
// every second one with weight 2 past 16 cells.
template <class F>
void for_each_edge_cell(int ai, int aj, int bi, int bj, F&& fn) {
    const int steps = std::max(std::abs(bi - ai), std::abs(bj - aj));
    if (steps <= 1) {
        fn(bi, bj, 1);
        return;
    }
    const int stride = steps > 16 ? 2 : 1;
    // a + round(d · t / steps), halves away from zero (as std::lround), in integers:
    // q = (2|d|t + steps) / (2 steps) kept as quotient and remainder from one t to the
    // next (the step adds 2|d|·stride < 2 · 2 steps: at most two carries).
    struct Walk {
        int q, r, add, sign;
    };
    const int den = 2 * steps;
    auto walk = [&](int d) {
        const int num = 2 * std::abs(d) * stride + steps;
        return Walk{num / den, num % den, 2 * std::abs(d) * stride, d < 0 ? -1 : 1};
    };
    auto advance = [den](Walk& wk) {
        wk.r += wk.add;
        while (wk.r >= den) wk.r -= den, ++wk.q;
    };
    Walk wi = walk(bi - ai), wj = walk(bj - aj);
    for (int t = stride; t <= steps; t += stride) {
        fn(ai + wi.sign * wi.q, aj + wj.sign * wj.q, stride);
        advance(wi);
        advance(wj);
    }
}

// Calls f(i, j) for every pixel of `f` whose centre lies within width/2 of segment ab.
template <class F>
void for_each_pixel_near_segment(const GridFrame& f, Vec2 a, Vec2 b, double width, F&& fn) {
    const double r = width / 2, r2 = r * r;
    int i0 = std::max(0, f.col(std::min(a.x, b.x) - r)),
        i1 = std::min(f.width - 1, f.col(std::max(a.x, b.x) + r));
    int j0 = std::max(0, f.row(std::min(a.y, b.y) - r)),
        j1 = std::min(f.height - 1, f.row(std::max(a.y, b.y) + r));
    Vec2 ab = b - a;
    double len2 = dot(ab, ab);
    // Per row, only the columns near the segment's line are tested (a pixel farther than
    // r + one pixel from the line is farther than r from the segment): a long diagonal infill
    // line tests a band, not its bounding box. The test itself is unchanged.
    const double ablen = std::sqrt(len2), reach = (r + f.pixel) * ablen;
    const bool band = std::abs(ab.y) > 1e-9 * (ablen + 1);
    for (int j = j0; j <= j1; ++j) {
        int lo = i0, hi = i1;
        if (band) {
            // |(x - a.x)·ab.y − (y − a.y)·ab.x| ≤ reach, solved for x at this row's centre.
            const double y = f.center(0, j).y, k = (y - a.y) * ab.x;
            double x1 = a.x + (k - reach) / ab.y, x2 = a.x + (k + reach) / ab.y;
            if (x1 > x2) std::swap(x1, x2);
            x1 = std::max(x1, std::min(a.x, b.x) - r - f.pixel);  // keeps col() in range
            x2 = std::min(x2, std::max(a.x, b.x) + r + f.pixel);
            if (x1 > x2) continue;
            lo = std::max(lo, f.col(x1) - 1);
            hi = std::min(hi, f.col(x2) + 1);
        }
        for (int i = lo; i <= hi; ++i) {
            Vec2 c = f.center(i, j);
            double t = len2 > 0 ? std::clamp(dot(c - a, ab) / len2, 0.0, 1.0) : 0.0;
            Vec2 d = c - (a + ab * t);
            if (dot(d, d) <= r2) fn(i, j);
        }
    }
}

// Sets to `value` every pixel whose centre lies within width/2 of segment ab.
void stamp_segment(Bitmap& image, Vec2 a, Vec2 b, double width, std::uint8_t value = 1);

// The pixels of `lattice` covering b (and two more each side).
GridFrame frame_on_lattice(const Bounds2& b, const GridFrame& lattice);

// An image on the lattice of a w x h grid, seen through a shift of (si, sj) whole pixels (grid
// cell (i, j) over image pixel (i + si, j + sj)): calls row(j, src, i0, i1) for every row j that
// overlaps the image, src[i] being the pixel under cell (i, j) for i in [i0, i1).
template <class F>
void for_each_shifted_row(const Bitmap& image, int si, int sj, int w, int h, F&& row) {
    const int cw = image.frame.width, ch = image.frame.height;
    const int i0 = std::max(0, -si), i1 = std::min(w, cw - si);
    if (i0 >= i1) return;
    for (int j = 0; j < h; ++j) {
        const int cj = j + sj;
        if (cj < 0 || cj >= ch) continue;
        row(j, image.data.data() + size_t(cj) * cw + si, i0, i1);
    }
}

}  // namespace fab::cleancolor
