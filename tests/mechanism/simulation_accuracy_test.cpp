// The simulation's joint projection and the verification's quick disjointness test: what each
// promises, on seeded random inputs and on the 62-bar scissor whose hinges used to drift apart.
#include <gtest/gtest.h>

#include <random>

#include "mechanism/algodoo_import.h"
#include "mechanism/analysis.h"
#include "mechanism/drive.h"
#include "mechanism/fit.h"
#include "mechanism/joint_projection.h"
#include "mechanism/region_overlap.h"
#include "mechanism/scene_generator.h"
#include "mechanism/simulation.h"

using namespace fab;
using namespace fab::mechanism;

namespace {

// A random star-shaped ring round c (counter-clockwise), radius in [r/2, r].
Path star(std::mt19937& rng, Vec2 c, double r, int n) {
    std::uniform_real_distribution<double> u(0.5, 1.0);
    Path p;
    for (int k = 0; k < n; ++k) p.push_back(c + rotate({r * u(rng), 0}, 2 * kPi * k / n));
    return p;
}

}  // namespace

TEST(JointProjection, ChainEndsOnItsHingesAndKeepsTheFixedAndDrivenOnes) {
    std::mt19937 rng(7);
    std::normal_distribution<double> jitter(0, 0.05);
    for (int trial = 0; trial < 50; ++trial) {
        // Bars of length 2 along x, hinged end to end; body 0 is the background.
        const int n = 12;
        std::vector<ProjectedBody> bodies(n + 1);
        std::vector<ProjectedJoint> joints;
        for (int k = 1; k <= n; ++k) {
            bodies[k] = {{2.0 * k - 1 + jitter(rng), jitter(rng)}, jitter(rng), 1.0, 3.0, {}, 0};
            ProjectedJoint j;
            j.a = k, j.b = k - 1, j.ra = {-1, 0}, j.rb = k == 1 ? Vec2{0, 0} : Vec2{1, 0};
            joints.push_back(j);
        }
        joints[3].weld = joints[3].driven = true;  // a motor's hinge: its angle stays
        joints[3].reference_angle = bodies[3].angle - bodies[4].angle;  // b − a
        const double before = joint_error(bodies, joints);
        EXPECT_GT(before, 0.01);
        project_joints(bodies, joints, 1e-9, 20);
        EXPECT_LT(joint_error(bodies, joints), 1e-9);
        EXPECT_NEAR(bodies[3].angle - bodies[4].angle, joints[3].reference_angle, 1e-9);
        EXPECT_EQ(bodies[0].centre.x, 0.0);  // the background does not move
        EXPECT_EQ(bodies[0].angle, 0.0);
    }
}

TEST(JointProjection, VelocitiesKeepTheJointsTogether) {
    // Two bars hinged at the origin's right end, moving apart; afterwards the hinge's ends move
    // alike (v + ω × r equal on both sides).
    std::vector<ProjectedBody> bodies(2);
    bodies[0] = {{-1, 0}, 0, 1, 3, {0.3, -0.2}, 0.5};
    bodies[1] = {{1, 0}, 0, 2, 1, {-0.4, 0.7}, -1.0};
    ProjectedJoint j;
    j.a = 0, j.b = 1, j.ra = {1, 0}, j.rb = {-1, 0};
    project_joints(bodies, {j}, 1e-12);
    auto end_speed = [](const ProjectedBody& b, Vec2 r) {
        return b.velocity + perp(rotate(r, b.angle)) * b.spin;
    };
    EXPECT_LT(distance(end_speed(bodies[0], j.ra), end_speed(bodies[1], j.rb)), 1e-9);
}

TEST(RegionOverlap, SaysApartOnlyWhenTheBooleanFindsNoArea) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-12, 12), ang(0, 2 * kPi);
    int apart = 0, together = 0;
    for (int trial = 0; trial < 600; ++trial) {
        Paths a{star(rng, {0, 0}, 10, 40)};
        if (trial % 2) a.push_back(reversed(star(rng, {0, 0}, 3, 12)));  // a hole
        Paths b{star(rng, {0, 0}, 4, 20)};
        if (trial % 3 == 0) b.push_back(reversed(star(rng, {0, 0}, 1.5, 8)));
        const Paths moved = transformed(b, Pose{{pos(rng), pos(rng)}, ang(rng)});
        const double shared = area(intersection(a, moved));
        if (!may_overlap(a, moved)) {
            ++apart;
            EXPECT_LT(shared, 1e-9) << "trial " << trial;
        } else {
            together += shared > 1e-9;
        }
    }
    // Both answers occur (inside the hole, outside, crossing), so the test can tell them apart.
    EXPECT_GT(apart, 50);
    EXPECT_GT(together, 50);
}

TEST(RegionOverlap, SeesARingInsideTheOther) {
    const Paths big{circle({0, 0}, 10, 48)};
    const Paths small{circle({1, 1}, 2, 24)};
    EXPECT_TRUE(may_overlap(big, small));
    EXPECT_TRUE(may_overlap(small, big));
    const Paths ring{circle({0, 0}, 10, 48), reversed(circle({0, 0}, 5, 48))};
    EXPECT_FALSE(may_overlap(ring, Paths{circle({0, 0}, 4, 24)}));  // in the hole
}

TEST(SimulationAccuracy, LongScissorKeepsItsHingesAndFollowsTheDrive) {
    // 62 bars hinged at ends and middles, no motor: rocked at its first hinge. Box2D alone left
    // the hinges 0.24 mm apart at 32 substeps (the pins have 0.4 mm of clearance).
    Scene s =
        read_scene(std::string(FABSYNTH_SOURCE_DIR) + "/tests/mechanism/scenes/scissor62.phn");
    drive_scene(s, {});
    fit_scene(s);
    anchor_static_parts(s);
    SimulationParams p;
    p.min_recurrence_s = 0.95 * 4.0;  // one rocking period, as the pipeline asks
    const Simulation sim = simulate(s, p);
    EXPECT_LE(sim.hinge_drift_mm, 0.1);
    EXPECT_EQ(sim.substeps, 4);
    EXPECT_TRUE(sim.periodic);
    // The first X opens and closes by the drive's 30 degrees each way, never folding flat.
    double lo = 1e9, hi = -1e9;
    for (const Frame& f : sim.frames) {
        const double a = rad2deg(f.poses[1].angle - f.poses[0].angle);
        lo = std::min(lo, a), hi = std::max(hi, a);
    }
    const double rest = rad2deg(s.parts[1].pose.angle - s.parts[0].pose.angle);
    EXPECT_NEAR(hi - rest, 30, 1.5);
    EXPECT_NEAR(rest - lo, 30, 1.5);
}

TEST(SimulationAccuracy, ProjectionThatDriftsGivesWayToThePlainRun) {
    // A generated mix (gear trains beside four-bars, 28 parts): with joint projection its hinges
    // drifted 0.52 mm at 32 substeps and the printed coupler and rocker collided; Box2D alone
    // keeps them within 0.03 mm at 4 substeps.
    Scene s = parse_scene_json(generate_scene("mix", 1015).dump(), "mix 1015");
    drive_scene(s, {});
    fit_scene(s);
    anchor_static_parts(s);
    const Simulation sim = simulate(s, SimulationParams{});
    EXPECT_LE(sim.hinge_drift_mm, SimulationParams{}.max_hinge_drift_mm);
    EXPECT_EQ(sim.substeps, 4);
}
