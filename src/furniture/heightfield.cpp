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

long right_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y) {
    return area_growth(hf.right.data() + y, p.right_far.data(), x, p.h);
}

long top_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y) {
    return area_growth(hf.top.data() + x, p.top_far.data(), y, p.w);
}

void add_part(HeightFields& hf, const RasterPart& p, int x, int y) {
    hf.right_area += right_area_gain(hf, p, x, y);
    hf.top_area += top_area_gain(hf, p, x, y);
    for (int r = 0; r < p.h; ++r) hf.right[y + r] = std::max(hf.right[y + r], x + p.right_far[r]);
    for (int c = 0; c < p.w; ++c) hf.top[x + c] = std::max(hf.top[x + c], y + p.top_far[c]);
}

}  // namespace fab::furniture
