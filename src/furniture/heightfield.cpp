#include "furniture/heightfield.h"

#include <algorithm>

namespace fab::furniture {

namespace {

// max(0, max_k f[k] - profile[k]) over k in [0, n): the docking offset against a height-field.
int max_gap(const int* f, const int* profile, int n) {
    int m = 0;
    for (int k = 0; k < n; ++k) m = std::max(m, f[k] - profile[k]);
    return m;
}

// sum_k max(0, shift + profile[k] - f[k]): the growth of the area below a height-field.
long area_growth(const int* f, const int* profile, int shift, int n) {
    int g = 0;  // int lanes vectorise; a board has far fewer than 2^31 pixels
    for (int k = 0; k < n; ++k) g += std::max(0, shift + profile[k] - f[k]);
    return g;
}

}  // namespace

int dock_from_right(const HeightFields& hf, const RasterPart& p, int y) {
    return max_gap(hf.right.data() + y, p.left_far.data(), p.h);
}

int dock_from_top(const HeightFields& hf, const RasterPart& p, int x) {
    return max_gap(hf.top.data() + x, p.bottom_far.data(), p.w);
}

void RangeMax::build(const std::vector<int>& f, int n, int max_len) {
    n_ = std::max(0, std::min(n, int(f.size())));
    int levels = 1;
    while ((2 << (levels - 1)) <= max_len) ++levels;
    level_.resize(size_t(levels) * n_);
    std::copy(f.begin(), f.begin() + n_, level_.begin());
    for (int j = 1; j < levels; ++j) {
        const int* prev = level_.data() + size_t(j - 1) * n_;
        int* cur = level_.data() + size_t(j) * n_;
        const int half = 1 << (j - 1), end = std::max(0, n_ - 2 * half + 1);
        for (int i = 0; i < end; ++i) cur[i] = std::max(prev[i], prev[i + half]);
    }
}

namespace {

int runs_gap(const RangeMax& rm, const std::vector<RasterPart::Run>& runs, int at) {
    int m = 0;
    for (const RasterPart::Run& r : runs) m = std::max(m, rm.max(at + r.k0, r.len) - r.value);
    return m;
}

}  // namespace

int dock_from_right(const RangeMax& rm, const RasterPart& p, int y) {
    return runs_gap(rm, p.left_runs, y);
}

int dock_from_top(const RangeMax& rm, const RasterPart& p, int x) {
    return runs_gap(rm, p.bottom_runs, x);
}

long right_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y) {
    return area_growth(hf.right.data() + y, p.right_far.data(), x, p.h);
}

long top_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y) {
    return area_growth(hf.top.data() + x, p.top_far.data(), y, p.w);
}

namespace {

// Area gain of a part whose non-empty lines `spans` (starting at line `at`) lie beyond a
// height-field with prefix sums `sums`, at depth `depth`; `far_sum`: the sum of the part's far
// profile over those lines.
long docked_area_gain(const std::vector<long>& sums, const std::vector<RasterPart::Run>& spans,
                      long far_sum, int depth, int at) {
    long g = far_sum;
    for (const RasterPart::Run& r : spans)
        g += long(depth) * r.len - (sums[at + r.k0 + r.len] - sums[at + r.k0]);
    return g;
}

}  // namespace

long docked_right_area_gain(const std::vector<long>& right_sums, const RasterPart& p, int x,
                            int y) {
    return docked_area_gain(right_sums, p.row_spans, p.right_sum, x, y);
}

long docked_top_area_gain(const std::vector<long>& top_sums, const RasterPart& p, int x, int y) {
    return docked_area_gain(top_sums, p.col_spans, p.top_sum, y, x);
}

void add_part(HeightFields& hf, const RasterPart& p, int x, int y) {
    hf.right_area += right_area_gain(hf, p, x, y);
    hf.top_area += top_area_gain(hf, p, x, y);
    for (int r = 0; r < p.h; ++r) hf.right[y + r] = std::max(hf.right[y + r], x + p.right_far[r]);
    for (int c = 0; c < p.w; ++c) hf.top[x + c] = std::max(hf.top[x + c], y + p.top_far[c]);
}

}  // namespace fab::furniture
