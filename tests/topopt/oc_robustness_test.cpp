// The OC update and the SIMP loop end, and give the same design, whatever the scale of the
// sensitivities: tiny (1e-185, which looped forever at l1 = 0, l2 = 5e-324), huge, overflowed
// (+inf), undefined (NaN), and targets no multiplier reaches within the move limit.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "topopt/oc_update.h"
#include "topopt/topopt.h"

using namespace fab::topopt;

namespace {

struct Case {
    std::vector<double> x, dc, dv, fixed;
    VolumeMap volume;
};

Case spread(int n, double scale) {
    Case c;
    c.x.assign(n, 0.5);
    c.dv.assign(n, 1.0);
    c.volume = {std::vector<double>(n, 1.0), 0.0};
    for (int e = 0; e < n; ++e) c.dc.push_back(-scale * std::exp(std::sin(e * 0.7) * 3.0));
    return c;
}

double sum(const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0);
}

}  // namespace

TEST(OcRobust, AnyScaleOfSensitivitiesMeetsTheVolume) {
    const int n = 300;
    const double target = 0.4 * n;
    for (double scale : {1e-300, 1e-185, 1e-40, 1.0, 1e40, 1e150, 1e300}) {
        Case c = spread(n, scale);
        std::vector<double> x_new;
        oc_update(c.x, c.dc, c.dv, c.volume, target, c.fixed, x_new);
        EXPECT_NEAR(sum(x_new), target, 1e-2 * target) << "scale " << scale;
        for (int e = 0; e < n; ++e) {
            EXPECT_LE(std::abs(x_new[e] - c.x[e]), 0.2 + 1e-12);
            EXPECT_GE(x_new[e], 0.0);
            EXPECT_LE(x_new[e], 1.0);
        }
    }
}

TEST(OcRobust, UnreachableTargetsTakeTheNearestBound) {
    Case c = spread(100, 1e-185);
    std::vector<double> x_new;
    // Above what the move limit allows: every element at x + move.
    oc_update(c.x, c.dc, c.dv, c.volume, 90.0, c.fixed, x_new);
    for (double v : x_new) EXPECT_DOUBLE_EQ(v, 0.7);
    // Below it: every element at x - move.
    oc_update(c.x, c.dc, c.dv, c.volume, 10.0, c.fixed, x_new);
    for (double v : x_new) EXPECT_DOUBLE_EQ(v, 0.3);
    // Elements at 0 cannot grow (OC is multiplicative): the rest take what they can.
    c.x.assign(100, 0.0);
    for (int e = 0; e < 50; ++e) c.x[e] = 0.5;
    oc_update(c.x, c.dc, c.dv, c.volume, 60.0, c.fixed, x_new);
    EXPECT_NEAR(sum(x_new), 35.0, 1e-9);
}

TEST(OcRobust, NonFiniteSensitivitiesEnd) {
    Case c = spread(100, 1.0);
    for (int e = 0; e < 100; e += 3) c.dc[e] = -INFINITY;
    for (int e = 1; e < 100; e += 7) c.dc[e] = NAN;
    std::vector<double> x_new;
    oc_update(c.x, c.dc, c.dv, c.volume, 50.0, c.fixed, x_new);
    EXPECT_NEAR(sum(x_new), 50.0, 0.5);
    for (int e = 0; e < 100; ++e) {
        EXPECT_TRUE(std::isfinite(x_new[e]));
        if (std::isinf(c.dc[e])) {
            EXPECT_DOUBLE_EQ(x_new[e], 0.7);  // overflowed: wants material at any multiplier
        }
    }
}

// The design does not depend on the loads' scale; the compliance scales as |f|^2.
TEST(OcRobust, ScaledLoadsGiveTheSameDesign) {
    Problem unit = mbb_problem(30, 10, 0.5, 3.0, 1.5, Filter::Density);
    unit.max_iter = 15;
    const Result a = optimize(unit);
    // Powers of two scale exactly; 1e-200 and 1e150 are rescaled inside (by powers of two).
    for (double s : {0x1p-700, 0x1p-20, 0x1p40, 1e-200, 1e150}) {
        Problem p = unit;
        for (auto& f : p.loads)
            for (double& v : f) v *= s;
        auto start = std::chrono::steady_clock::now();
        const Result b = optimize(p);
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  20.0);
        EXPECT_NEAR(a.iterations, b.iterations, 1) << s;
        double worst = 0;
        for (size_t e = 0; e < a.densities.size(); ++e)
            worst = std::max(worst, std::abs(a.densities[e] - b.densities[e]));
        // 1e-200 and 1e150 are not powers of two: equal within the bisection's tolerance.
        EXPECT_LT(worst, 0.02) << s;
        const double expect = a.compliance * s * s;
        if (expect > 1e-290) {
            EXPECT_NEAR(b.compliance, expect, 1e-2 * expect) << s;
        }
    }
    // 1e200: the compliance itself overflows a double; one clear error, not a hang.
    Problem huge = unit;
    huge.max_iter = 5;
    for (auto& f : huge.loads)
        for (double& v : f) v *= 1e200;
    EXPECT_THROW(optimize(huge), fab::InputError);
}
