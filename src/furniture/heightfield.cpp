#include "furniture/heightfield.h"

#include <algorithm>

namespace fab::furniture {

int dock_from_right(const HeightFields& hf, const RasterPart& p, int y) {
    int x = 0;
    for (int r = 0; r < p.h; ++r)
        if (p.right[r] > 0) x = std::max(x, hf.right[y + r] - p.left[r]);
    return x;
}

int dock_from_top(const HeightFields& hf, const RasterPart& p, int x) {
    int y = 0;
    for (int c = 0; c < p.w; ++c)
        if (p.top[c] > 0) y = std::max(y, hf.top[x + c] - p.bottom[c]);
    return y;
}

long right_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y) {
    long gain = 0;
    if (p.full) {  // branch-free, vectorised
        const int* f = hf.right.data() + y;
        const int e = x + p.w;
        for (int r = 0; r < p.h; ++r) gain += std::max(0, e - f[r]);
        return gain;
    }
    for (int r = 0; r < p.h; ++r)
        if (p.right[r] > 0) gain += std::max(0, x + p.right[r] - hf.right[y + r]);
    return gain;
}

long top_area_gain(const HeightFields& hf, const RasterPart& p, int x, int y) {
    long gain = 0;
    if (p.full) {
        const int* f = hf.top.data() + x;
        const int e = y + p.h;
        for (int c = 0; c < p.w; ++c) gain += std::max(0, e - f[c]);
        return gain;
    }
    for (int c = 0; c < p.w; ++c)
        if (p.top[c] > 0) gain += std::max(0, y + p.top[c] - hf.top[x + c]);
    return gain;
}

void add_part(HeightFields& hf, const RasterPart& p, int x, int y) {
    hf.right_area += right_area_gain(hf, p, x, y);
    hf.top_area += top_area_gain(hf, p, x, y);
    for (int r = 0; r < p.h; ++r)
        if (p.right[r] > 0) hf.right[y + r] = std::max(hf.right[y + r], x + p.right[r]);
    for (int c = 0; c < p.w; ++c)
        if (p.top[c] > 0) hf.top[x + c] = std::max(hf.top[x + c], y + p.top[c]);
}

}  // namespace fab::furniture
