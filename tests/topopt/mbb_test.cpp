// The MBB half-beam of top88 against the reference code's figures (Octave 7.3 on this machine).
#include <gtest/gtest.h>

#include "topopt/topopt.h"

using namespace fab::topopt;

namespace {

Result run(int nelx, int nely, double rmin, Filter filter, int max_iter = 1000) {
    Problem p = mbb_problem(nelx, nely, 0.5, 3.0, rmin, filter);
    p.max_iter = max_iter;
    return optimize(p);
}

double first_compliance(int nelx, int nely) {
    Problem p = mbb_problem(nelx, nely, 0.5, 3.0, 1.5, Filter::Sensitivity);
    p.max_iter = 1;
    return optimize(p).compliance_history.at(0);
}

}  // namespace

TEST(Mbb, FirstIterationComplianceMatchesTop88) {
    EXPECT_NEAR(first_compliance(60, 20), 1007.0221, 1007.0221 * 1e-4);
    EXPECT_NEAR(first_compliance(150, 50), 1033.0446, 1033.0446 * 1e-4);
    EXPECT_NEAR(first_compliance(300, 100), 1052.1190, 1052.1190 * 1e-4);
}

TEST(Mbb, SensitivityFilter60x20) {
    Result r = run(60, 20, 1.5, Filter::Sensitivity);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.compliance, 203.1925, 203.1925 * 0.005);
    EXPECT_NEAR(r.iterations, 94, 5);
    EXPECT_NEAR(r.volume_fraction, 0.5, 1e-3);
}

TEST(Mbb, DensityFilter60x20) {
    Result r = run(60, 20, 1.5, Filter::Density);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.compliance, 218.8032, 218.8032 * 0.005);
    EXPECT_NEAR(r.iterations, 127, 5);
    EXPECT_NEAR(r.volume_fraction, 0.5, 1e-3);
}

TEST(Mbb, DensityFilter150x50) {
    Result r = run(150, 50, 2.0, Filter::Density);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.compliance, 200.8855, 200.8855 * 0.005);
    EXPECT_NEAR(r.iterations, 391, 5);
}

TEST(Mbb, DensityFilter300x100StoppedAt40) {
    Result r = run(300, 100, 4.0, Filter::Density, 40);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.iterations, 40);
    EXPECT_NEAR(r.compliance, 207.0004, 207.0004 * 0.005);
}
