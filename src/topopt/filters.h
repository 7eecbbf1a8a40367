// Sensitivity and density filters of top88 (Sigmund 1997; Bruns & Tortorelli 2001; Bourdin
// 2001): cone weights H_ij = max(0, rmin - dist(i, j)) over the elements within ceil(rmin) - 1
// rows/columns, built once as a sparse row matrix with its row sums Hs.
#pragma once
#include <vector>

namespace fab::topopt {

struct FilterMatrix {
    int n = 0;
    std::vector<int> rowptr, cols;    // compressed rows; element index j * nelx + i
    std::vector<double> weights, hs;  // hs = row sums
};

FilterMatrix build_filter(int nelx, int nely, double rmin);

// out = H * in
void multiply(const FilterMatrix& H, const std::vector<double>& in, std::vector<double>& out);

// Sensitivity filter (top88 line 49): dc = H (x .* dc) ./ Hs ./ max(1e-3, x).
void filter_sensitivities(const FilterMatrix& H, const std::vector<double>& x,
                          std::vector<double>& dc);
// Density filter (top88 line 75): xPhys = (H x) ./ Hs.
void filter_densities(const FilterMatrix& H, const std::vector<double>& x,
                      std::vector<double>& xphys);
// Chain rule through the density filter (top88 lines 51-52): g = H (g ./ Hs).
void filter_gradient(const FilterMatrix& H, std::vector<double>& g);

}  // namespace fab::topopt
