// End to end on every bundled example: proven-optimal layouts, watertight meshes, no collision
// over all frames; a mirrored mechanism gives the same figures; meshes of carved stacks close.
#include "mechanism/pipeline.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "mechanism/layered_mesh.h"
#include "mechanism/stack_pieces.h"

using namespace fab;
using namespace fab::mechanism;

namespace {

std::string example(const std::string& name) {
    return std::string(FABSYNTH_SOURCE_DIR) + "/examples/mechanism/" + name;
}

// Each example runs once per test binary (the suites below share the results).
const PipelineResult& run(const std::string& path) {
    static std::map<std::string, PipelineResult> done;
    auto it = done.find(path);
    if (it != done.end()) return it->second;
    PipelineParams p;
    p.csp.seconds = 30;
    return done.emplace(path, run_pipeline(read_scene(path), p, path)).first->second;
}

Scene mirrored(Scene s) {
    for (Part& p : s.parts) {
        for (Path& ring : p.shape) {
            for (Vec2& v : ring) v.x = -v.x;
            ring = reversed(ring);
        }
        p.pose.position.x = -p.pose.position.x;
        p.pose.angle = -p.pose.angle;
    }
    for (Joint& j : s.joints) {
        j.anchor.x = -j.anchor.x;
        j.motor.speed_deg_s = -j.motor.speed_deg_s;
    }
    return s;
}

}  // namespace

class Examples : public ::testing::TestWithParam<std::string> {};

TEST_P(Examples, OptimalWatertightCollisionFree) {
    const PipelineResult& r = run(example(GetParam()));
    // Proven optimal, or (scissor.json: nested 2N deep by its hinges) one layer per part, taken
    // because the optimum would print more than twice as tall.
    bool flat = false;
    for (const std::string& w : r.warnings) flat |= w.rfind("one layer per part", 0) == 0;
    EXPECT_TRUE(r.depth.optimal || (flat && r.depth.greedy));
    EXPECT_EQ(r.verification.collisions, 0)
        << (r.verification.examples.empty()
                ? ""
                : r.verification.examples[0].a + " / " + r.verification.examples[0].b);
    for (size_t k = 0; k < r.meshes.size(); ++k) {
        EXPECT_TRUE(r.checks[k].watertight())
            << r.solids[k].name << ": open " << r.checks[k].open_edges << ", non-manifold "
            << r.checks[k].non_manifold_edges;
        EXPECT_GT(r.meshes[k].volume(), 0) << r.solids[k].name;
    }
    // The chassis carries every frame's reactions (T − 1 steps after the rest pose), solved as at
    // most two equivalent right-hand sides per background joint.
    if (r.chassis.method == "topopt") {
        EXPECT_EQ(r.chassis.load_cases, static_cast<int>(r.simulation.frames.size()) - 1);
        int background = 0;
        for (const Joint& j : r.scene.joints)
            background += j.b == kBackground && !r.scene.parts[j.a].is_static;
        EXPECT_GE(r.chassis.reduced_cases, 1);
        EXPECT_LE(r.chassis.reduced_cases, 2 * background);
    }
    // The chassis prints as one piece, and every background axle is held by a plate or a layer.
    for (size_t k = 0; k < r.solids.size(); ++k)
        if (r.solids[k].part < 0) {
            EXPECT_EQ(r.checks[k].parts, 1) << "chassis pieces";
        }
    EXPECT_EQ(r.chassis_plan.unheld, 0);
    // Every part lies within its interval's z range.
    for (const PartSolid& s : r.solids) {
        if (s.part < 0 || s.slabs.empty()) continue;
        EXPECT_GE(s.slabs.front().z0, z_bottom(r.depth.l[s.node], {}) - 1e-9) << s.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Mechanism, Examples,
                         ::testing::Values("fourbar.json", "crank_slider.json", "gear_train.json",
                                           "scissor.json", "wheel_arm.json", "three_leg.json",
                                           "yoke_fins.json", "machine.json", "mixer.json",
                                           "fourbar.phn", "crank_slider.phn", "yoke.phn"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

TEST(Pipeline, SpecificExamplesBehaveAsDesigned) {
    const PipelineResult& yoke = run(example("yoke_fins.json"));
    int fins = 0;
    for (const PartSolid& s : yoke.solids) fins += s.name == "yoke" ? s.fins : 0;
    EXPECT_GE(fins, 2);  // the free yoke is held by fins in both guides
    const PipelineResult& scissor = run(example("scissor.json"));
    EXPECT_EQ(scissor.analysis.chassis, -1);  // no chassis: hidden driver only
    EXPECT_EQ(scissor.solids.size(), 4u);
    const PipelineResult& gears = run(example("gear_train.json"));
    ASSERT_EQ(gears.graph.layerings.size(), 1u);  // the two central gears
    EXPECT_EQ(gears.analysis.names[gears.graph.layerings[0].a] +
                  gears.analysis.names[gears.graph.layerings[0].b],
              "G1G2");
    const PipelineResult& machine = run(example("machine.json"));
    EXPECT_GE(machine.solids.size(), 16u);
    EXPECT_EQ(machine.chassis.method, "topopt");
    // Its joints lie 150 mm apart: 10 % cannot join them, the target rises to a connected one.
    EXPECT_TRUE(machine.chassis.connected);
    EXPECT_GT(machine.chassis.volume_fraction, 0.10);
    EXPECT_LE(machine.chassis.volume_fraction, 0.40);
}

// Chassis kind (thesis 2.1.4): the mixer's middle beater has its axle crossed by the beaters above
// and below, so only a crankshaft layer next to it can hold it; the crank-slider's plates share no
// free axle column (each guide hangs from a different plate), so they are joined as a crankshaft;
// the three-leg keeps plates (its crankshaft is the crank) and loses the axle pieces left loose
// between its legs.
TEST(Pipeline, ChassisKinds) {
    const PipelineResult& mixer = run(example("mixer.json"));
    EXPECT_EQ(mixer.chassis_kind(), "crankshaft");
    EXPECT_FALSE(mixer.chassis_plan.plates_apart);
    int by_layer = 0;
    for (const AxleHold& h : mixer.chassis_plan.holds) {
        if (h.by != AxleHold::By::Layer) continue;
        ++by_layer;
        EXPECT_EQ(h.coverers.size(), 2u);
        EXPECT_TRUE(h.layer == mixer.depth.l[h.node] - 1 || h.layer == mixer.depth.h[h.node] + 1);
    }
    EXPECT_EQ(by_layer, 1);
    EXPECT_EQ(mixer.verification.collisions, 0);
    const PipelineResult& slider = run(example("crank_slider.json"));
    EXPECT_EQ(slider.chassis_kind(), "crankshaft");
    EXPECT_TRUE(slider.chassis_plan.plates_apart);
    const PipelineResult& legs = run(example("three_leg.json"));
    EXPECT_EQ(legs.chassis_kind(), "plates");
    EXPECT_EQ(legs.chassis_plan.fragments, 2);
}

// The chassis with all T frames as right-hand sides and with the exactly reduced ones: the same
// structure (the optimiser sees the same compliance and sensitivities).
TEST(Pipeline, ReducedLoadCasesGiveTheSameChassis) {
    const PipelineResult& r = run(example("crank_slider.json"));
    ChassisParams all;
    all.reduce_loads = false;
    ChassisResult full = synthesize_chassis(r.scene, r.simulation, r.analysis, all);
    EXPECT_EQ(full.load_cases, r.chassis.load_cases);
    EXPECT_EQ(full.reduced_cases, r.chassis.load_cases);  // T right-hand sides
    EXPECT_EQ(r.chassis.reduced_cases, 2);
    EXPECT_DOUBLE_EQ(full.volume_fraction, r.chassis.volume_fraction);
    EXPECT_NEAR(full.area_mm2, r.chassis.area_mm2, 1e-6 * r.chassis.area_mm2);
    std::printf("chassis of crank_slider: T = %d right-hand sides %.2f s, reduced to %d: %.2f s\n",
                full.load_cases, full.optimisation_seconds, r.chassis.reduced_cases,
                r.chassis.optimisation_seconds);
}

TEST(StackPieces, SeparatesWhatOnlyTouchesAcrossAGap) {
    Paths sq = {rectangle({0, 0}, {10, 10})}, far = {rectangle({20, 0}, {30, 10})};
    std::vector<Slab> slabs{{0, 2, unite(sq, far)}, {2, 4, sq}, {4, 5, {}}, {5, 7, sq}};
    StackPieces p = stack_pieces(slabs);
    ASSERT_EQ(p.volume.size(), 3u);  // the column 0..4, the far block, the block above the gap
    EXPECT_NEAR(p.volume[p.largest()], 400.0, 1e-6);
    EXPECT_FALSE(p.joins(0, 2, 5, 7, slabs));
    EXPECT_TRUE(p.joins(0, 2, 2, 4, slabs));
    std::vector<Slab> kept = keep_piece(slabs, p, p.largest());
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_NEAR(area(kept[0].section), 100.0, 1e-6);
}

TEST(Pipeline, MirroredMechanismGivesTheSameFigures) {
    Scene s = read_scene(example("wheel_arm.json"));
    PipelineParams p;
    PipelineResult a = run_pipeline(s, p), b = run_pipeline(mirrored(s), p);
    Json ja = report_json(a), jb = report_json(b);
    for (const char* k : {"parts", "layers_total", "inclusions", "layerings", "csp_optimal",
                          "collisions", "watertight"})
        EXPECT_EQ(ja[k], jb[k]) << k;
    EXPECT_EQ(a.simulation.frames.size(), b.simulation.frames.size());
}

TEST(LayeredMesh, CarvedStackIsClosedWithTheRightVolume) {
    Paths plate = {rectangle({0, 0}, {40, 20})};
    Paths slot = difference(plate, {rectangle({10, 5}, {30, 15})});
    // Two cut-outs touching at (20, 14): part_geometry separates such touching vertices.
    Paths pinched = separate_touching_vertices(
        difference(plate, {rectangle({0, 6}, {20, 14}), rectangle({20, 14}, {34, 20})}));
    std::vector<Slab> slabs{
        {0, 2, plate}, {2, 2.4, slot}, {2.4, 4.4, slot}, {4.4, 5, pinched}, {5, 7, plate}};
    Mesh m = layered_mesh(slabs);
    MeshCheck c = check_mesh(m);
    EXPECT_TRUE(c.watertight()) << c.open_edges << " " << c.non_manifold_edges;
    double expect = 0;
    for (const Slab& s : slabs) expect += area(s.section) * (s.z1 - s.z0);
    EXPECT_NEAR(m.volume(), expect, 1e-6 * expect);
}

TEST(Cli, BadScenesExitTwoWithoutOutput) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "fabsynth_mechanism_cli";
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto write = [&](const std::string& name, const std::string& text) {
        std::FILE* f = std::fopen((dir / name).c_str(), "w");
        std::fputs(text.c_str(), f);
        std::fclose(f);
        return (dir / name).string();
    };
    const std::string bin = FABSYNTH_BINARY;
    std::vector<std::string> bad = {
        write("empty.json", R"({"parts": []})"),
        write("cross.json",
              R"({"parts": [{"name": "x", "polygon": [[0,0],[10,10],[10,0],[0,10]]}]})"),
        write(
            "ghost.json",
            R"({"parts": [{"name": "x", "box": [5, 5]}], "joints": [{"a": "x", "b": "y", "anchor": [0, 0]}]})"),
        write("nan.phn",
              "Scene.addBox { geomID := 1; body := 1; pos := [NaN, 0]; size := [1, 1] };"),
        write("broken.json", "{\"parts\": [")};
    for (const std::string& scene : bad) {
        fs::path out = dir / "out";
        std::string cmd = bin + " mechanism " + scene + " -o " + out.string() + " 2>" +
                          (dir / "err.txt").string();
        int rc = std::system(cmd.c_str());
        EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2) << scene;
        EXPECT_FALSE(fs::exists(out)) << scene;
        std::FILE* f = std::fopen((dir / "err.txt").c_str(), "r");
        char line[512] = {0};
        ASSERT_TRUE(std::fgets(line, sizeof line, f));
        std::fclose(f);
        EXPECT_EQ(std::string(line).rfind("fabsynth: error: " + scene, 0), 0u) << line;
    }
}

TEST(Cli, WritesEveryOutput) {
    namespace fs = std::filesystem;
    fs::path out = fs::temp_directory_path() / "fabsynth_mechanism_out";
    fs::remove_all(out);
    std::string cmd = std::string(FABSYNTH_BINARY) + " mechanism " + example("fourbar.json") +
                      " -o " + out.string() + " --quiet > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    for (const char* f : {"layout.json", "frames.json", "layout.svg", "report.json",
                          "parts/crank.stl", "parts/chassis.stl"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    Json report = read_json_file((out / "report.json").string());
    EXPECT_EQ(report["collisions"], 0);
    EXPECT_EQ(report["csp_optimal"], true);
    EXPECT_EQ(report["parts"], 4);
}

// A bar turning 0.5 rad between two frames sweeps through a block it clears at both frames: the
// frames alone miss it, the in-between poses (verification max_step) find it.
TEST(Verification, InBetweenPosesCatchWhatFramesMiss) {
    PartSolid bar, block;
    bar.name = "bar", bar.part = 0, bar.node = 0;
    block.name = "block", block.part = 1, block.node = 1;
    bar.slabs = {{0, 2, {rectangle({0, -0.5}, {40, 0.5})}}};
    const Vec2 c{30 * std::cos(0.25), 30 * std::sin(0.25)};
    block.slabs = {{0, 2, {rectangle(c - Vec2{1, 1}, c + Vec2{1, 1})}}};
    Simulation sim;
    for (double a : {0.0, 0.5}) sim.frames.push_back({0, {Pose{{0, 0}, a}, Pose{}}, {}});
    VerificationParams frames_only;
    frames_only.max_step = 0;
    EXPECT_EQ(verify({bar, block}, sim, frames_only).collisions, 0);
    Verification v = verify({bar, block}, sim);  // default: 2 mm between checks
    EXPECT_EQ(v.collisions, 1);
    ASSERT_EQ(v.examples.size(), 1u);
    EXPECT_EQ(v.examples[0].frame, 0);
    EXPECT_GT(v.examples[0].area, 0.5);
}
