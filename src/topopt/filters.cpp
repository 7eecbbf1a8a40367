#include "topopt/filters.h"

#include <algorithm>
#include <cmath>

namespace fab::topopt {

FilterMatrix build_filter(int nelx, int nely, double rmin) {
    FilterMatrix H;
    H.n = nelx * nely;
    const int reach = std::max(0, int(std::ceil(rmin)) - 1);
    const int side = 2 * reach + 1;
    H.rowptr.reserve(H.n + 1);
    H.cols.reserve(size_t(H.n) * side * side);
    H.weights.reserve(size_t(H.n) * side * side);
    H.hs.assign(H.n, 0.0);
    H.rowptr.push_back(0);
    for (int j = 0; j < nely; ++j) {
        for (int i = 0; i < nelx; ++i) {
            double sum = 0;
            for (int l = std::max(j - reach, 0); l <= std::min(j + reach, nely - 1); ++l) {
                for (int k = std::max(i - reach, 0); k <= std::min(i + reach, nelx - 1); ++k) {
                    double w = rmin - std::sqrt(double((i - k) * (i - k) + (j - l) * (j - l)));
                    if (w <= 0) continue;  // top88 stores max(0, .): zeros add nothing
                    H.cols.push_back(l * nelx + k);
                    H.weights.push_back(w);
                    sum += w;
                }
            }
            H.hs[j * nelx + i] = sum;
            H.rowptr.push_back(int(H.cols.size()));
        }
    }
    return H;
}

void multiply(const FilterMatrix& H, const std::vector<double>& in, std::vector<double>& out) {
    out.resize(H.n);
    for (int r = 0; r < H.n; ++r) {
        double s = 0;
        for (int k = H.rowptr[r]; k < H.rowptr[r + 1]; ++k) s += H.weights[k] * in[H.cols[k]];
        out[r] = s;
    }
}

void filter_sensitivities(const FilterMatrix& H, const std::vector<double>& x,
                          std::vector<double>& dc) {
    std::vector<double> xdc(H.n), out;
    for (int e = 0; e < H.n; ++e) xdc[e] = x[e] * dc[e];
    multiply(H, xdc, out);
    for (int e = 0; e < H.n; ++e) dc[e] = out[e] / H.hs[e] / std::max(1e-3, x[e]);
}

void filter_densities(const FilterMatrix& H, const std::vector<double>& x,
                      std::vector<double>& xphys) {
    multiply(H, x, xphys);
    for (int e = 0; e < H.n; ++e) xphys[e] /= H.hs[e];
}

void filter_gradient(const FilterMatrix& H, std::vector<double>& g) {
    std::vector<double> scaled(H.n);
    for (int e = 0; e < H.n; ++e) scaled[e] = g[e] / H.hs[e];
    multiply(H, scaled, g);  // H is symmetric: H' = H
}

}  // namespace fab::topopt
