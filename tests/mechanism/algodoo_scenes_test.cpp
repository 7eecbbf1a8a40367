// Algodoo scenes as users draw them (issue #20): the shared reference scene that used to loop in
// the OC update, a scissor without a motor, and a see-saw beside a gear train with planes,
// springs, groups and fixjoints (tests/mechanism/scenes/make_scenes.py writes them).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "mechanism/algodoo_import.h"
#include "mechanism/pipeline.h"
#include "mechanism_properties.h"

using namespace fab;
using namespace fab::mechanism;

namespace {

std::string scene_file(const std::string& name) {
    return std::string(FABSYNTH_SOURCE_DIR) + "/tests/mechanism/scenes/" + name;
}

bool any_warning(const std::vector<std::string>& w, const std::string& part) {
    for (const std::string& s : w)
        if (s.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(AlgodooScenes, SharedFourBarAndGearsEndsPrintable) {
    const std::string path =
        std::string(FABSYNTH_SHARED_DATA) + "/../reference/example-fourbar-gears.phn";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not on this machine";
    PipelineResult r = run_pipeline(read_scene(path), {}, path);
    EXPECT_EQ(printable_problem(r), "");
    EXPECT_EQ(r.chassis.method, "topopt");
    // It looped forever in oc_update; 3.2 s of CPU on this machine (the limit catches a hang, not a
    // slow machine).
    EXPECT_LT(r.seconds["total"].get<double>(), 60.0);
    std::printf("example-fourbar-gears.phn: %.2f s\n", r.seconds["total"].get<double>());
}

TEST(AlgodooScenes, ScissorWithoutMotorIsRockedAndPrintable) {
    PipelineResult r = run_pipeline(read_scene(scene_file("scissor8.phn")), fast_pipeline_params());
    EXPECT_EQ(printable_problem(r), "");
    EXPECT_EQ(r.solids.size(), 8u);
    EXPECT_TRUE(any_warning(r.warnings, "no motor"));
    EXPECT_TRUE(any_warning(r.warnings, "--drive"));
    EXPECT_TRUE(r.simulation.periodic);  // one rocking period, not 30 still frames
    EXPECT_GT(r.simulation.frames.size(), 200u);
}

TEST(AlgodooScenes, PlanesSpringsGroupsAndFixjointsConvert) {
    const Scene s = read_scene(scene_file("seesaw_gears.phn"));
    EXPECT_TRUE(any_warning(s.warnings, "2 Scene.addSpring"));
    EXPECT_TRUE(any_warning(s.warnings, "2 Scene.addGroup"));
    EXPECT_TRUE(any_warning(s.warnings, "5 Scene.addPlane"));
    int moving = 0;
    for (const Part& p : s.parts) moving += !p.is_static;
    EXPECT_EQ(moving, 4);  // the lever (with its seats and balls) and three gears
    PipelineResult r = run_pipeline(s, fast_pipeline_params());
    EXPECT_EQ(printable_problem(r), "");
}

TEST(AlgodooScenes, JointsToPlanesHoldToTheWorld) {
    const std::string phn = R"(
Scene.addPlane { geomID := 5; body := 0; pos := [0, -1]; angle := 0; glued := true };
Scene.addBox { geomID := 10; body := 10; pos := [0, 0]; angle := 0; size := [0.4, 0.05] };
Scene.addBox { geomID := 11; body := 11; pos := [1, 0]; angle := 0; size := [0.2, 0.2] };
Scene.addHinge { geom0 := 5; geom0pos := [0, 0]; geom1 := 10; geom1pos := [-0.15, 0]; motor := true; motorSpeed := 1 };
Scene.addFixjoint { geom0 := 11; geom0pos := [0, 0]; geom1 := 5; geom1pos := [1, 1] };
Scene.addSpring { geom0 := 10; geom1 := 11 };
)";
    Scene s = parse_phn(phn, "t.phn");
    ASSERT_EQ(s.parts.size(), 2u);
    EXPECT_FALSE(s.parts[0].is_static);
    EXPECT_TRUE(s.parts[1].is_static);  // fixed to a plane: part of the chassis's base
    ASSERT_EQ(s.joints.size(), 1u);
    EXPECT_EQ(s.joints[0].b, kBackground);
    EXPECT_NEAR(s.joints[0].anchor.x, -150.0, 1e-9);
    EXPECT_TRUE(s.joints[0].motor.on);
    EXPECT_TRUE(any_warning(s.warnings, "1 Scene.addSpring"));
    // A joint on a geometry that is nowhere is still an error.
    EXPECT_THROW(parse_phn(phn + "Scene.addHinge { geom0 := 10; geom1 := 99 };", "t.phn"),
                 InputError);
}

TEST(AlgodooScenes, DriveNamesAHingeOrFails) {
    Scene s = read_scene(scene_file("scissor8.phn"));
    DriveParams d;
    d.hinge = "#2";
    Scene t = s;
    EXPECT_NE(drive_scene(t, d).find("hinge #2"), std::string::npos);
    EXPECT_GT(t.joints[1].motor.sweep_deg, 0);
    d.hinge = "#99";
    t = s;
    EXPECT_THROW(drive_scene(t, d), InputError);
    d.hinge = "nothing";
    EXPECT_THROW(drive_scene(t, d), InputError);
}
