// SIMP on problems other than the MBB reference: several load cases, symmetry, passive
// elements, volume schedules, the Eigen fallback, and the errors for problems that cannot work.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "topopt/topopt.h"

using namespace fab::topopt;
using fab::circle;
using fab::Paths;
using fab::rectangle;

namespace {

// A 40x20 plate on two bottom corner pins; optional horizontal loads at the top corners.
Problem plate(bool left_load, bool right_load) {
    Problem p;
    p.nelx = 40;
    p.nely = 20;
    p.volfrac = 0.3;
    p.rmin = 1.5;
    p.filter = Filter::Sensitivity;
    fix_nodes(p, {p.node(0, 0), p.node(p.nelx, 0)}, true, true);
    int c = 0;
    if (left_load) add_force(p, c++, {p.node(0, p.nely)}, {1, 0});
    if (right_load) add_force(p, c++, {p.node(p.nelx, p.nely)}, {-1, 0});
    return p;
}

double mirror_asymmetry(const Problem& p, const std::vector<double>& x) {
    double worst = 0;
    for (int j = 0; j < p.nely; ++j)
        for (int i = 0; i < p.nelx; ++i)
            worst = std::max(worst, std::abs(x[p.element(i, j)] - x[p.element(p.nelx - 1 - i, j)]));
    return worst;
}

}  // namespace

TEST(MultiLoad, OppositeLoadsGiveSymmetricStructure) {
    Problem both = plate(true, true);
    Result r = optimize(both);
    EXPECT_LT(mirror_asymmetry(both, r.densities), 1e-6);
    ASSERT_EQ(r.case_compliance.size(), 2u);
    EXPECT_NEAR(r.case_compliance[0], r.case_compliance[1], 1e-6 * r.case_compliance[0]);
    // One of the two loads alone gives a lopsided structure: the symmetry comes from the sum.
    Problem one = plate(true, false);
    Result s = optimize(one);
    EXPECT_GT(mirror_asymmetry(one, s.densities), 0.5);
}

TEST(MultiLoad, SummedComplianceIsSumOfSingleCases) {
    Problem both = plate(true, true);
    both.max_iter = 15;
    Result r = optimize(both);
    std::vector<double> cases = evaluate_compliance(both, r.densities);
    double single = evaluate_compliance(plate(true, false), r.densities).at(0) +
                    evaluate_compliance(plate(false, true), r.densities).at(0);
    EXPECT_NEAR(cases[0] + cases[1], single, 1e-9 * single);
    // The optimiser's reported objective is that same sum at its last analysis.
    EXPECT_NEAR(r.compliance, r.case_compliance[0] + r.case_compliance[1], 1e-12 * r.compliance);
}

TEST(Metamorphic, MirroredMbbGivesSameComplianceAndMirroredDesign) {
    Problem p = mbb_problem(60, 20, 0.5, 3.0, 1.5, Filter::Sensitivity);
    Problem q = p;  // load at the top-right node, x fixed on the right edge, y at bottom-left
    q.fixed_dofs.clear();
    for (int j = 0; j <= q.nely; ++j) q.fixed_dofs.push_back(2 * q.node(q.nelx, j));
    q.fixed_dofs.push_back(2 * q.node(0, 0) + 1);
    q.loads.assign(1, std::vector<double>(q.dofs(), 0.0));
    q.loads[0][2 * q.node(q.nelx, q.nely) + 1] = -1.0;
    Result a = optimize(p), b = optimize(q);
    EXPECT_NEAR(a.compliance, b.compliance, 1e-6 * a.compliance);
    EXPECT_NEAR(a.iterations, b.iterations, 1);
    double worst = 0;
    for (int j = 0; j < p.nely; ++j)
        for (int i = 0; i < p.nelx; ++i)
            worst = std::max(worst, std::abs(a.densities[p.element(i, j)] -
                                             b.densities[p.element(p.nelx - 1 - i, j)]));
    EXPECT_LT(worst, 1e-3);
}

TEST(Passive, VoidAndSolidElementsKeepTheirValues) {
    Problem p = mbb_problem(60, 20, 0.4, 3.0, 1.5, Filter::Density);
    p.max_iter = 30;
    set_passive(p, {circle({30, 10}, 5)}, Passive::Void);
    set_passive(p, {rectangle({50, 0}, {60, 3})}, Passive::Solid);
    Result r = optimize(p);
    int voids = 0, solids = 0;
    for (int e = 0; e < p.elements(); ++e) {
        if (p.passive[e] == Passive::Void) {
            EXPECT_EQ(r.densities[e], 0.0);
            ++voids;
        }
        if (p.passive[e] == Passive::Solid) {
            EXPECT_EQ(r.densities[e], 1.0);
            ++solids;
        }
    }
    EXPECT_EQ(voids, 80);  // half-integer lattice points within 5 of the centre: 2 (10+10+8+8+4)
    EXPECT_EQ(solids, 30);
    EXPECT_NEAR(r.volume_fraction, 0.4, 2e-3);
}

TEST(Schedule, EachStageReachesItsVolume) {
    Problem p = mbb_problem(60, 20, 0.5, 3.0, 1.5, Filter::Sensitivity);
    p.volfrac_schedule = {0.5, 0.4, 0.3};
    p.max_iter = 60;
    Result r = optimize(p);
    ASSERT_EQ(r.stages.size(), 3u);
    for (const Stage& s : r.stages) {
        double mean = 0;
        for (double v : s.densities) mean += v;
        EXPECT_NEAR(mean / p.elements(), s.volfrac, 2e-3);
    }
    EXPECT_LT(r.stages[0].compliance, r.stages[1].compliance);  // less material, less stiff
    EXPECT_LT(r.stages[1].compliance, r.stages[2].compliance);
    EXPECT_EQ(r.iterations,
              r.stages[0].iterations + r.stages[1].iterations + r.stages[2].iterations);
}

TEST(Solver, EigenFallbackAgreesWithCholmod) {
    Problem p = mbb_problem(30, 10, 0.5, 3.0, 1.5, Filter::Density);
    p.max_iter = 10;
    Result a = optimize(p, {Solver::Cholmod}), b = optimize(p, {Solver::EigenLDLT});
    ASSERT_EQ(a.compliance_history.size(), b.compliance_history.size());
    for (size_t k = 0; k < a.compliance_history.size(); ++k)
        EXPECT_NEAR(a.compliance_history[k], b.compliance_history[k],
                    1e-8 * a.compliance_history[k]);
}

TEST(Callback, SeesEveryIterationAndCanStop) {
    Problem p = mbb_problem(30, 10, 0.5, 3.0, 1.5, Filter::Sensitivity);
    int calls = 0;
    Result r = optimize(p, {}, [&](const Iteration& it) {
        EXPECT_EQ(it.iteration, ++calls);
        EXPECT_NEAR(it.volume, 0.5, 2e-3);
        return it.iteration < 7;
    });
    EXPECT_EQ(calls, 7);
    EXPECT_EQ(r.iterations, 7);
    EXPECT_FALSE(r.converged);
}

// ---- problems that cannot be solved ---------------------------------------------------------

namespace {
std::string error_of(const Problem& p) {
    try {
        optimize(p);
    } catch (const fab::InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(BadProblem, NoSupports) {
    Problem p = mbb_problem(20, 10, 0.5, 3, 1.5, Filter::Sensitivity);
    p.fixed_dofs.clear();
    EXPECT_NE(error_of(p).find("no supports"), std::string::npos) << error_of(p);
}

TEST(BadProblem, SupportsThatLetItSlideOrRotate) {
    Problem p = mbb_problem(20, 10, 0.5, 3, 1.5, Filter::Sensitivity);
    p.fixed_dofs = {2 * p.node(0, 0), 2 * p.node(0, 5)};  // x only
    EXPECT_NE(error_of(p).find("vertically"), std::string::npos) << error_of(p);
    p.fixed_dofs = {2 * p.node(3, 0), 2 * p.node(3, 0) + 1};  // one pin: free to rotate
    EXPECT_NE(error_of(p).find("rotate"), std::string::npos) << error_of(p);
    p.fixed_dofs = {2 * p.node(3, 0) + 1, 2 * p.node(9, 0) + 1,
                    2 * p.node(3, 0)};  // pin + roller: fine
    EXPECT_EQ(error_of(p), "");
}

TEST(BadProblem, VolumeFractionOutsideRange) {
    for (double v : {0.0, -0.2, 1.5, std::nan("")}) {
        Problem p = mbb_problem(20, 10, v, 3, 1.5, Filter::Sensitivity);
        EXPECT_NE(error_of(p).find("volume fraction"), std::string::npos) << v;
    }
    Problem full = mbb_problem(20, 10, 1.0, 3, 1.5, Filter::Sensitivity);
    full.max_iter = 3;
    EXPECT_EQ(error_of(full), "");  // 1 is allowed: (0, 1]
}

TEST(BadProblem, LoadsMissingOrOnlyOnFixedDofs) {
    Problem p = mbb_problem(20, 10, 0.5, 3, 1.5, Filter::Sensitivity);
    p.loads.clear();
    EXPECT_NE(error_of(p).find("no loads"), std::string::npos);
    p = mbb_problem(20, 10, 0.5, 3, 1.5, Filter::Sensitivity);
    p.loads[0].assign(p.dofs(), 0.0);
    p.loads[0][2 * p.node(0, 3)] = 1.0;  // an x force on the x-fixed edge
    EXPECT_NE(error_of(p).find("no force on a free"), std::string::npos);
    p.loads[0].resize(7);
    EXPECT_NE(error_of(p).find("entries"), std::string::npos);
}

TEST(BadProblem, SingularStiffnessFromFloatingPart) {
    // Emin = 0 and a void column cutting the beam: the right part floats.
    Problem p;
    p.nelx = 20;
    p.nely = 10;
    p.Emin = 0.0;
    for (int j = 0; j <= p.nely; ++j) fix_nodes(p, {p.node(0, j)}, true, true);
    add_force(p, 0, {p.node(p.nelx, p.nely)}, {0, -1});
    set_passive(p, {rectangle({10, 0}, {11, 10})}, Passive::Void);
    EXPECT_NE(error_of(p).find("singular"), std::string::npos) << error_of(p);
    p.Emin = 1e-9;  // modified SIMP: the soft void holds it
    p.max_iter = 2;
    EXPECT_EQ(error_of(p), "");
}

TEST(VolumeSearch, KeepsTheLastConnectedStage) {
    // A cantilever clamped on the left, loaded at the right middle: thin enough, it breaks.
    Problem p;
    p.nelx = 60;
    p.nely = 30;
    p.rmin = 1.5;
    p.filter = Filter::Sensitivity;
    p.max_iter = 40;
    std::vector<fab::Vec2> edge;
    for (int j = 0; j <= p.nely; ++j) {
        fix_nodes(p, {p.node(0, j)}, true, true);
        edge.push_back(p.node_position(0, j));
    }
    add_force(p, 0, {p.node(p.nelx, p.nely / 2)}, {0, -1});
    const std::vector<std::vector<fab::Vec2>> anchors = {edge,
                                                         {p.node_position(p.nelx, p.nely / 2)}};
    const std::vector<double> schedule = {0.3, 0.2, 0.1, 0.05, 0.02, 0.01};
    VolumeSearch v = smallest_connected_volume(p, schedule, anchors);
    ASSERT_TRUE(v.connected);
    EXPECT_TRUE(check_group_connectivity(p, v.result.densities, anchors).connected);
    EXPECT_NEAR(v.result.volume_fraction, v.volfrac, 2e-3);
    // 1 % of the domain cannot bridge 60 elements: the search stopped before the end, and the
    // next target gave a disconnected structure.
    size_t k = 0;
    while (schedule[k] != v.volfrac) ++k;
    ASSERT_LT(k + 1, schedule.size()) << v.volfrac;
    EXPECT_GT(k, 0u);
    EXPECT_FALSE(check_group_connectivity(p, v.result.stages[k + 1].densities, anchors).connected);
    std::printf("smallest connected volume fraction: %g\n", v.volfrac);
    EXPECT_THROW(smallest_connected_volume(p, {0.1, 0.2}, anchors), fab::InputError);
}

TEST(Chassis, ThesisDefaultsAndFourHingeForces) {
    Problem p = chassis_problem({-20, -10}, {81, 40});  // 2 mm: 41 x 20 elements
    EXPECT_EQ(p.nelx, 41);
    EXPECT_EQ(p.nely, 20);
    EXPECT_EQ(p.E0, 2300.0);
    EXPECT_EQ(p.nu, 0.35);
    EXPECT_EQ(p.volfrac, 0.10);
    // Anchored at two points, four time frames of a hinge force turning around.
    auto [ai, aj] = nearest_node(p, {-20, -10});
    auto [bi, bj] = nearest_node(p, {-20, 30});
    fix_nodes(p, {p.node(ai, aj), p.node(bi, bj)}, true, true);
    auto [hi, hj] = nearest_node(p, {60, 10});
    for (int t = 0; t < 4; ++t)
        add_force(p, t, {p.node(hi, hj)}, {std::cos(t * 1.5708), std::sin(t * 1.5708)});
    // At 10 % this small grid only grows grey one-element members, which the 0.25 contour
    // of the smoothed field no longer joins (the thesis would then stop reducing); 25 % is solid.
    p.volfrac = 0.25;
    p.max_iter = 300;
    Result r = optimize(p);
    EXPECT_EQ(r.case_compliance.size(), 4u);
    EXPECT_NEAR(r.volume_fraction, 0.25, 2e-3);
    Connectivity c = check_connectivity(p, r.densities, support_and_load_points(p));
    EXPECT_TRUE(c.connected);
    if (!c.connected) {
        for (int j = p.nely - 1; j >= 0; --j) {
            for (int i = 0; i < p.nelx; ++i)
                std::putchar(r.densities[p.element(i, j)] > 0.5   ? '#'
                             : r.densities[p.element(i, j)] > 0.1 ? '+'
                                                                  : '.');
            std::putchar('\n');
        }
        for (int m : c.missing) std::printf("missing %d\n", m);
        std::printf("iterations %d volume %g\n", r.iterations, r.volume_fraction);
    }
    Paths shape = outline(p, r.densities);
    EXPECT_GT(area(shape), 0.2 * 82 * 40);
}
