// Stage tests: the Q4 element matrix, the filter matrix, the OC update.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "topopt/filters.h"
#include "topopt/oc_update.h"
#include "topopt/q4_element.h"

using namespace fab::topopt;

TEST(Q4Element, ClosedFormEqualsGaussQuadrature) {
    for (double nu : {0.0, 0.3, 0.35, 0.45}) {
        ElementMatrix a = q4_stiffness(nu), b = q4_stiffness_by_quadrature(nu);
        for (int k = 0; k < 64; ++k)
            EXPECT_NEAR(a[k], b[k], 1e-12) << "nu " << nu << " entry " << k;
    }
}

TEST(Q4Element, Top88EntriesAndRigidBodyModes) {
    ElementMatrix k = q4_stiffness(0.3);
    // KE(1,1) = (12 - 4 nu) / (24 (1 - nu^2)); KE(1,2) = (3 + 3 nu) / (24 (1 - nu^2)).
    EXPECT_NEAR(k[0], (12 - 4 * 0.3) / 24.0 / (1 - 0.09), 1e-15);
    EXPECT_NEAR(k[1], (3 + 3 * 0.3) / 24.0 / (1 - 0.09), 1e-15);
    // Translations and the rotation (u, v) = (-y, x) about the centre carry no energy.
    const double cx[4] = {-0.5, 0.5, 0.5, -0.5}, cy[4] = {-0.5, -0.5, 0.5, 0.5};
    double modes[3][8];
    for (int n = 0; n < 4; ++n) {
        modes[0][2 * n] = 1, modes[0][2 * n + 1] = 0;
        modes[1][2 * n] = 0, modes[1][2 * n + 1] = 1;
        modes[2][2 * n] = -cy[n], modes[2][2 * n + 1] = cx[n];
    }
    for (auto& m : modes)
        for (int r = 0; r < 8; ++r) {
            double v = 0;
            for (int c = 0; c < 8; ++c) v += k[r * 8 + c] * m[c];
            EXPECT_NEAR(v, 0.0, 1e-14);
        }
    for (int r = 0; r < 8; ++r)
        for (int c = 0; c < 8; ++c) EXPECT_DOUBLE_EQ(k[r * 8 + c], k[c * 8 + r]);
}

TEST(Filter, ConeWeightsOfTop88) {
    FilterMatrix H = build_filter(5, 4, 1.5);
    // Interior element (2, 1): itself 1.5, four edge neighbours 0.5, four diagonal 1.5 - sqrt(2).
    const int e = 1 * 5 + 2;
    EXPECT_EQ(H.rowptr[e + 1] - H.rowptr[e], 9);
    EXPECT_NEAR(H.hs[e], 1.5 + 4 * 0.5 + 4 * (1.5 - std::sqrt(2.0)), 1e-14);
    // Corner element: itself, two edge neighbours, one diagonal.
    EXPECT_NEAR(H.hs[0], 1.5 + 2 * 0.5 + (1.5 - std::sqrt(2.0)), 1e-14);
    // rmin 1 keeps only the element itself (ceil(rmin) - 1 = 0 neighbours).
    FilterMatrix I = build_filter(5, 4, 1.0);
    EXPECT_EQ(I.cols.size(), 20u);
}

TEST(Filter, SymmetricAndPreservesUniformField) {
    const int nx = 12, ny = 7;
    FilterMatrix H = build_filter(nx, ny, 2.7);
    auto weight = [&](int r, int c) {
        for (int k = H.rowptr[r]; k < H.rowptr[r + 1]; ++k)
            if (H.cols[k] == c) return H.weights[k];
        return 0.0;
    };
    for (int r = 0; r < H.n; ++r)
        for (int k = H.rowptr[r]; k < H.rowptr[r + 1]; ++k)
            EXPECT_EQ(weight(H.cols[k], r), H.weights[k]);
    std::vector<double> x(H.n, 0.37), y;
    filter_densities(H, x, y);
    for (double v : y) EXPECT_NEAR(v, 0.37, 1e-15);
}

TEST(OcUpdate, MeetsVolumeWithinBisectionToleranceAndMoveLimit) {
    const int n = 200;
    std::vector<double> x(n, 0.5), dc(n), dv(n, 1.0), fixed(n, -1.0), x_new;
    for (int e = 0; e < n; ++e) dc[e] = -std::exp(std::sin(e * 0.7) * 3.0);  // widely spread
    fixed[3] = 0.0;
    fixed[4] = 1.0;
    VolumeMap volume{std::vector<double>(n, 1.0), 0.0};
    const double target = 0.4 * n;
    double change = oc_update(x, dc, dv, volume, target, fixed, x_new);
    double sum = std::accumulate(x_new.begin(), x_new.end(), 0.0);
    EXPECT_NEAR(sum, target, 1e-2 * target);
    EXPECT_NEAR(change, 0.5, 1e-15);  // the passive element jumping to 0 or 1 sets the change
    EXPECT_EQ(x_new[3], 0.0);
    EXPECT_EQ(x_new[4], 1.0);
    for (int e = 0; e < n; ++e) {
        if (fixed[e] >= 0) continue;
        EXPECT_LE(std::abs(x_new[e] - x[e]), 0.2 + 1e-15);
        EXPECT_GE(x_new[e], 0.0);
        EXPECT_LE(x_new[e], 1.0);
    }
}
