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
    // a + round(d · t / steps), halves away from zero (as std::lround), in integers: on the major
    // axis (|d| = steps) that is a + t exactly; on the other, q = (2|d|t + steps) / (2 steps) kept
    // as quotient and remainder from one t to the next (the step adds 2|d|·stride < 2 · 2 steps:
    // at most two carries).
    const bool along_i = std::abs(bi - ai) >= std::abs(bj - aj);
    const int dmin = along_i ? bj - aj : bi - ai, dmaj = along_i ? bi - ai : bj - aj;
    const int den = 2 * steps, add = 2 * std::abs(dmin) * stride;
    const int smin = dmin < 0 ? -1 : 1, smaj = dmaj < 0 ? -1 : 1;
    int q = (add + steps) / den, r = (add + steps) % den;
    auto walk = [&](auto&& cell) {
        for (int t = stride; t <= steps; t += stride) {
            cell(smaj * t, smin * q);
            r += add;
            while (r >= den) r -= den, ++q;
        }
    };
    if (along_i)
        walk([&](int u, int v) { fn(ai + u, aj + v, stride); });
    else
        walk([&](int u, int v) { fn(ai + v, aj + u, stride); });
}

// The x extent [xl, xh] of the points of a row y within r of segment ab (false: none), with
// what does not depend on the row computed once. Exact up to rounding (of the order of 1e-15 of
// the coordinates).
class CapsuleRows {
  public:
    CapsuleRows(Vec2 a, Vec2 b, double r) : a_(a), b_(b), ab_(b - a), r2_(r * r) {
        // The band: |ab.x k - ab.y u| <= r |ab| and 0 <= ab.x u + ab.y k <= |ab|^2 (u = x - a.x,
        // k = y - a.y), both linear in k.
        len2_ = dot(ab_, ab_);
        const double reach = r * std::sqrt(len2_);
        if (ab_.y != 0) slope_ = ab_.x / ab_.y, half_ = reach / std::abs(ab_.y);
        if (ab_.x != 0) along_ = -ab_.y / ab_.x, span_ = len2_ / ab_.x;
        reach_ = reach;
    }
    bool row(double y, double& xl, double& xh) const {
        xl = 1e300, xh = -1e300;
        for (Vec2 p : {a_, b_}) {  // the discs at the ends
            const double dy = y - p.y, q = r2_ - dy * dy;
            if (q < 0) continue;
            const double half = std::sqrt(q);
            xl = std::min(xl, p.x - half), xh = std::max(xh, p.x + half);
        }
        if (!(len2_ > 0)) return xl <= xh;
        const double k = y - a_.y;
        double lo = -1e300, hi = 1e300;
        if (ab_.y != 0) {
            const double m = k * slope_;
            lo = m - half_, hi = m + half_;
        } else if (std::abs(ab_.x * k) > reach_)
            lo = 1, hi = 0;
        if (ab_.x != 0) {
            double u1 = k * along_, u2 = u1 + span_;
            if (u1 > u2) std::swap(u1, u2);
            lo = std::max(lo, u1), hi = std::min(hi, u2);
        } else if (ab_.y * k < 0 || ab_.y * k > len2_)
            lo = 1, hi = 0;
        if (lo <= hi) xl = std::min(xl, a_.x + lo), xh = std::max(xh, a_.x + hi);
        return xl <= xh;
    }

  private:
    Vec2 a_, b_, ab_;
    double r2_, len2_ = 0, reach_ = 0, slope_ = 0, half_ = 0, along_ = 0, span_ = 0;
};

// Calls f(i, j) for every pixel of `f` whose centre lies within width/2 of segment ab.
template <class F>
void for_each_pixel_near_segment(const GridFrame& f, Vec2 a, Vec2 b, double width, F&& fn) {
    const double r = width / 2, r2 = r * r;
    int i0 = std::max(0, f.col(std::min(a.x, b.x) - r)),
        i1 = std::min(f.width - 1, f.col(std::max(a.x, b.x) + r));
    int j0 = std::max(0, f.row(std::min(a.y, b.y) - r)),
        j1 = std::min(f.height - 1, f.row(std::max(a.y, b.y) + r));
    const Vec2 ab = b - a;
    const double len2 = dot(ab, ab);
    // Per row, only the columns whose centre lies within the capsule of radius r (1 + 1e-6) +
    // 1e-9 are tested (a long diagonal infill line tests a band, not its bounding box), and
    // those within the capsule of radius r (1 - 1e-6) - 1e-9 are passed without the test: the
    // rounding of the capsule's extent is far smaller than the margins. The same pixels, in
    // the same order, as the test of every pixel.
    const double r_in = r * (1 - 1e-6) - 1e-9;
    const CapsuleRows outer(a, b, r * (1 + 1e-6) + 1e-9), inner(a, b, std::max(r_in, 0.0));
    auto cols = [&](const CapsuleRows& capsule, double y, double& cl, double& ch) {
        double xl, xh;
        if (!capsule.row(y, xl, xh)) return false;
        cl = (xl - f.origin.x) / f.pixel - 0.5, ch = (xh - f.origin.x) / f.pixel - 0.5;
        return true;
    };
    for (int j = j0; j <= j1; ++j) {
        const double y = f.center(0, j).y;
        double cl, ch;
        if (!cols(outer, y, cl, ch)) continue;
        const int lo = std::max(i0, int(std::floor(std::max(cl, -1e9)))),
                  hi = std::min(i1, int(std::ceil(std::min(ch, 1e9))));
        int in_lo = hi + 1, in_hi = hi;
        if (r_in > 0 && cols(inner, y, cl, ch)) {
            const double ul = std::ceil(cl), uh = std::floor(ch);
            if (ul > -1e9 && uh < 1e9) in_lo = int(ul), in_hi = int(uh);
        }
        for (int i = lo; i <= hi; ++i) {
            if (i >= in_lo && i <= in_hi) {
                fn(i, j);
                continue;
            }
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
