#include "furniture/occupancy.h"

#include <algorithm>
#include <bit>

namespace fab::furniture {

Occupancy::Occupancy(int w, int h)
    : w_(w),
      h_(h),
      rw_((w + 63) / 64),
      cw_((h + 63) / 64),
      rows_(size_t(h) * rw_, 0),
      cols_(size_t(w) * cw_, 0) {}

namespace {
void set_range(std::uint64_t* bits, int a, int b, bool on = true) {  // bits [a, b)
    for (int k = a >> 6; a < b; ++k) {
        int lo = a & 63, hi = std::min(64, b - (k << 6));
        std::uint64_t m = (hi == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << hi) - 1)) &
                          (~std::uint64_t(0) << lo);
        if (on)
            bits[k] |= m;
        else
            bits[k] &= ~m;
        a = (k + 1) << 6;
    }
}
}  // namespace

void Occupancy::reset(int w, int h) {
    w_ = w, h_ = h, rw_ = (w + 63) / 64, cw_ = (h + 63) / 64;
    rows_.assign(size_t(h) * rw_, 0);
    cols_.assign(size_t(w) * cw_, 0);
}

int Occupancy::first_set(const std::uint64_t* bits, int n, int a, int b) {
    b = std::min(b, n);
    for (int i = a; i < b;) {
        std::uint64_t m = bits[i >> 6] >> (i & 63);
        if (m) {
            int r = i + std::countr_zero(m);
            return r < b ? r : -1;
        }
        i = ((i >> 6) + 1) << 6;
    }
    return -1;
}

int Occupancy::first_clear(const std::uint64_t* bits, int n, int a) {
    for (int i = a; i < n;) {
        std::uint64_t m = ~bits[i >> 6] >> (i & 63);
        if (m) return std::min(n, i + std::countr_zero(m));
        i = ((i >> 6) + 1) << 6;
    }
    return std::max(a, n);
}

int Occupancy::decollide(const RasterPart& p, int x, int y, bool horizontal) const {
    int d = 0;
    const auto& lines = horizontal ? p.runs : p.col_runs;
    const int base_line = horizontal ? y : x;
    const int n_lines = horizontal ? h_ : w_;
    const int len = horizontal ? w_ : h_;
    for (int guard = 0; guard < 1000000; ++guard) {
        bool moved = false;
        const int shift = (horizontal ? x : y) + d;
        for (int l = 0; l < lines.size(); ++l) {
            int line = base_line + l;
            if (line >= n_lines) break;
            const std::uint64_t* bits =
                horizontal ? &rows_[size_t(line) * rw_] : &cols_[size_t(line) * cw_];
            auto run = lines[l];
            for (size_t k = 0; k + 1 < run.size(); k += 2) {
                int hit = first_set(bits, len, shift + run[k], shift + run[k + 1]);
                if (hit < 0) continue;
                d = std::max(d + 1, first_clear(bits, len, hit) - run[k] - (horizontal ? x : y));
                moved = true;
                break;
            }
            if (moved) break;
        }
        if (!moved) return d;
    }
    return d;
}

int Occupancy::decollide_right(const RasterPart& p, int x, int y) const {
    return decollide(p, x, y, true);
}
int Occupancy::decollide_up(const RasterPart& p, int x, int y) const {
    return decollide(p, x, y, false);
}

void Occupancy::add(const RasterPart& p, int x, int y) {
    paint(p, x, y, true);
}
void Occupancy::remove(const RasterPart& p, int x, int y) {
    paint(p, x, y, false);
}

void Occupancy::paint(const RasterPart& p, int x, int y, bool on) {
    for (int r = 0; r < p.h; ++r) {
        auto run = p.runs[r];
        for (size_t k = 0; k + 1 < run.size(); k += 2)
            set_range(&rows_[size_t(y + r) * rw_], x + run[k], x + run[k + 1], on);
    }
    for (int c = 0; c < p.w; ++c) {
        auto run = p.col_runs[c];
        for (size_t k = 0; k + 1 < run.size(); k += 2)
            set_range(&cols_[size_t(x + c) * cw_], y + run[k], y + run[k + 1], on);
    }
}

bool Occupancy::any_in_row(int y, int x0, int x1) const {
    x1 = std::min(x1, w_);
    if (x0 >= x1 || y >= h_) return false;
    const std::uint64_t* row = &rows_[size_t(y) * rw_];
    int w0 = x0 >> 6, w1 = (x1 - 1) >> 6;
    for (int k = w0; k <= w1; ++k) {
        std::uint64_t m = ~std::uint64_t(0);
        if (k == w0) m &= ~std::uint64_t(0) << (x0 & 63);
        if (k == w1 && ((x1 & 63) != 0)) m &= ~std::uint64_t(0) >> (64 - (x1 & 63));
        if (row[k] & m) return true;
    }
    return false;
}

bool Occupancy::collides(const RasterPart& p, int x, int y) const {
    for (int r = 0; r < p.h; ++r) {
        auto run = p.runs[r];
        for (size_t k = 0; k + 1 < run.size(); k += 2)
            if (any_in_row(y + r, x + run[k], x + run[k + 1])) return true;
    }
    return false;
}

namespace {
int prev_set(const std::uint64_t* bits, int x) {  // largest set index < x, or -1
    if (x <= 0) return -1;
    int k = (x - 1) >> 6;
    std::uint64_t m = bits[k] & (~std::uint64_t(0) >> (63 - ((x - 1) & 63)));
    while (true) {
        if (m) return k * 64 + 63 - std::countl_zero(m);
        if (--k < 0) return -1;
        m = bits[k];
    }
}
}  // namespace

int Occupancy::prev_in_row(int y, int x) const {
    return y >= h_ ? -1 : prev_set(&rows_[size_t(y) * rw_], std::min(x, w_));
}
int Occupancy::prev_in_col(int x, int y) const {
    return x >= w_ ? -1 : prev_set(&cols_[size_t(x) * cw_], std::min(y, h_));
}

int Occupancy::free_left(const RasterPart& p, int x, int y) const {
    int d = x;
    for (int r = 0; r < p.h && d > 0; ++r) {
        auto run = p.runs[r];
        for (size_t k = 0; k + 1 < run.size(); k += 2)
            d = std::min(d, x + run[k] - prev_in_row(y + r, x + run[k]) - 1);
    }
    return std::max(d, 0);
}

int Occupancy::free_down(const RasterPart& p, int x, int y) const {
    int d = y;
    for (int c = 0; c < p.w && d > 0; ++c) {
        auto run = p.col_runs[c];
        for (size_t k = 0; k + 1 < run.size(); k += 2)
            d = std::min(d, y + run[k] - prev_in_col(x + c, y + run[k]) - 1);
    }
    return std::max(d, 0);
}

}  // namespace fab::furniture
