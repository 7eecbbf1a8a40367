#include "topopt/q4_element.h"

#include <cmath>

namespace fab::topopt {

ElementMatrix q4_stiffness(double nu) {
    // KE = 1/(1-nu^2)/24 * ([A11 A12; A12' A11] + nu [B11 B12; B12' B11]), top88 lines 11-16.
    const double A11[4][4] = {{12, 3, -6, -3}, {3, 12, 3, 0}, {-6, 3, 12, -3}, {-3, 0, -3, 12}};
    const double A12[4][4] = {{-6, -3, 0, 3}, {-3, -6, -3, -6}, {0, -3, -6, 3}, {3, -6, 3, -6}};
    const double B11[4][4] = {{-4, 3, -2, 9}, {3, -4, -9, 4}, {-2, -9, -4, -3}, {9, 4, -3, -4}};
    const double B12[4][4] = {{2, -3, 4, -9}, {-3, 2, 9, -2}, {4, 9, 2, 3}, {-9, -2, 3, 2}};
    const double s = 1.0 / (1.0 - nu * nu) / 24.0;
    ElementMatrix k{};
    for (int r = 0; r < 8; ++r) {
        for (int c = 0; c < 8; ++c) {
            int br = r / 4, bc = c / 4, i = r % 4, j = c % 4;
            double a, b;
            if (br == bc) {
                a = A11[i][j];
                b = B11[i][j];
            } else if (br == 0) {
                a = A12[i][j];
                b = B12[i][j];
            } else {  // transposed off-diagonal block
                a = A12[j][i];
                b = B12[j][i];
            }
            k[r * 8 + c] = s * (a + nu * b);
        }
    }
    return k;
}

ElementMatrix q4_stiffness_by_quadrature(double nu) {
    // Unit square element in natural coordinates xi, eta in [-1, 1]; corners CCW from lower-left.
    const double cx[4] = {-1, 1, 1, -1}, cy[4] = {-1, -1, 1, 1};
    const double g = 1.0 / std::sqrt(3.0);
    const double d = 1.0 / (1.0 - nu * nu);
    const double D[3][3] = {{d, d * nu, 0}, {d * nu, d, 0}, {0, 0, d * (1 - nu) / 2}};
    ElementMatrix k{};
    for (double xi : {-g, g}) {
        for (double eta : {-g, g}) {
            // Element side 1: x = (xi + 1) / 2, so d/dx = 2 d/dxi; det J = 1/4.
            double B[3][8] = {};
            for (int n = 0; n < 4; ++n) {
                double dndx = 2 * 0.25 * cx[n] * (1 + cy[n] * eta);
                double dndy = 2 * 0.25 * cy[n] * (1 + cx[n] * xi);
                B[0][2 * n] = dndx;
                B[1][2 * n + 1] = dndy;
                B[2][2 * n] = dndy;
                B[2][2 * n + 1] = dndx;
            }
            for (int r = 0; r < 8; ++r)
                for (int c = 0; c < 8; ++c) {
                    double v = 0;
                    for (int a = 0; a < 3; ++a)
                        for (int b = 0; b < 3; ++b) v += B[a][r] * D[a][b] * B[b][c];
                    k[r * 8 + c] += v * 0.25;  // weight 1 x det J
                }
        }
    }
    return k;
}

}  // namespace fab::topopt
