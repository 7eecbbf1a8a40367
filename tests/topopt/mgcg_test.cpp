// MGCG (mgcg.h) against the direct CHOLMOD solve: same displacements on one analysis, and the
// same SIMP run (top88's MBB figures) within the reference tolerances.
#include "topopt/mgcg.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/polygon.h"
#include "topopt/fem_assembly.h"
#include "topopt/topopt.h"

using namespace fab::topopt;

TEST(Mgcg, LevelsHalveWhileEven) {
    EXPECT_EQ(mgcg_levels(60, 20), 3);    // 30x10, 15x5
    EXPECT_EQ(mgcg_levels(300, 100), 3);  // 150x50, 75x25
    EXPECT_EQ(mgcg_levels(600, 200), 4);
    EXPECT_EQ(mgcg_levels(61, 20), 1);
}

TEST(Mgcg, DisplacementsMatchCholmodOnRandomDensities) {
    Problem p = mbb_problem(40, 20, 0.5, 3.0, 1.5, Filter::Density);
    p.loads.push_back(std::vector<double>(p.dofs(), 0.0));
    p.loads[1][2 * p.node(40, 20)] = 1.0;  // a second, horizontal case
    std::vector<double> modulus(p.elements());
    unsigned s = 7;
    for (double& m : modulus) {
        s = s * 1103515245u + 12345u;
        double x = 1e-3 + ((s >> 16) % 1000) / 1000.0;
        m = p.Emin + std::pow(x, 3) * (p.E0 - p.Emin);
    }
    FemSolver direct(p, Solver::Cholmod), mg(p, Solver::Mgcg);
    std::vector<std::vector<double>> a, b;
    direct.solve(modulus, a);
    mg.solve(modulus, b);
    ASSERT_EQ(b.size(), 2u);
    for (int t = 0; t < 2; ++t) {
        double err = 0, ref = 0;
        for (int k = 0; k < p.dofs(); ++k)
            err = std::max(err, std::abs(a[t][k] - b[t][k])),
            ref = std::max(ref, std::abs(a[t][k]));
        EXPECT_LT(err, 1e-6 * ref) << "case " << t;
    }
    for (int d : p.fixed_dofs) EXPECT_EQ(b[0][d], 0.0);
}

TEST(Mgcg, MbbDensityFilterMatchesTop88Run) {
    Problem p = mbb_problem(60, 20, 0.5, 3.0, 1.5, Filter::Density);
    Result a = optimize(p, {Solver::Cholmod}), b = optimize(p, {Solver::Mgcg});
    EXPECT_NEAR(b.compliance, a.compliance, 0.005 * a.compliance);
    EXPECT_NEAR(b.iterations, a.iterations, 5);
    EXPECT_NEAR(b.volume_fraction, 0.5, 1e-3);
}

TEST(Mgcg, AutoKeepsCholmodOnSmallOrOddGrids) {
    EXPECT_EQ(resolve_solver(mbb_problem(60, 20, 0.5, 3, 1.5, Filter::Density), Solver::Auto),
              Solver::Cholmod);
    EXPECT_EQ(resolve_solver(mbb_problem(61, 20, 0.5, 3, 1.5, Filter::Density), Solver::Mgcg),
              Solver::Cholmod);
    EXPECT_EQ(resolve_solver(mbb_problem(150, 50, 0.5, 3, 2, Filter::Density), Solver::Auto),
              Solver::Mgcg);
    EXPECT_EQ(resolve_solver(mbb_problem(151, 50, 0.5, 3, 2, Filter::Density), Solver::Auto),
              Solver::Cholmod);
}

// The reference top88 figures of mbb_test.cpp (Octave 7.3), reached with MGCG instead.
TEST(Mgcg, Top88DensityFilter150x50) {
    Problem p = mbb_problem(150, 50, 0.5, 3.0, 2.0, Filter::Density);
    Result r = optimize(p, {Solver::Mgcg});
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.compliance, 200.8855, 200.8855 * 0.005);
    EXPECT_NEAR(r.iterations, 391, 5);
}

TEST(Mgcg, Top88DensityFilter300x100StoppedAt40) {
    Problem p = mbb_problem(300, 100, 0.5, 3.0, 4.0, Filter::Density);
    p.max_iter = 40;
    Result r = optimize(p, {Solver::Mgcg});
    EXPECT_EQ(r.iterations, 40);
    EXPECT_NEAR(r.compliance, 207.0004, 207.0004 * 0.005);
    EXPECT_NEAR(r.compliance_history.at(0), 1052.1190, 1052.1190 * 1e-4);
}

TEST(Mgcg, SingularIsAnInputErrorAndIllConditionedFallsBackToCholmod) {
    // As BadProblem.SingularStiffnessFromFloatingPart: Emin = 0, a void column, the right floats.
    Problem p;
    p.nelx = 20;
    p.nely = 10;
    p.Emin = 0.0;
    for (int j = 0; j <= p.nely; ++j) fix_nodes(p, {p.node(0, j)}, true, true);
    add_force(p, 0, {p.node(p.nelx, p.nely)}, {0, -1});
    set_passive(p, {fab::rectangle({10, 0}, {11, 10})}, Passive::Void);
    p.max_iter = 2;
    std::string error;
    try {
        optimize(p, {Solver::Mgcg});
    } catch (const fab::InputError& e) {
        error = e.what();
    }
    EXPECT_NE(error.find("singular"), std::string::npos) << error;
    p.Emin = 1e-9;  // held only by 1e-9 material: CG stalls, CHOLMOD takes over and solves it
    Result mg = optimize(p, {Solver::Mgcg}), direct = optimize(p, {Solver::Cholmod});
    EXPECT_NEAR(mg.compliance, direct.compliance, 1e-9 * direct.compliance);
}
