// End to end through the `fabsynth` binary: outputs parsed back, bad specs exit 2 without
// leaving files, same seed gives the same bytes.
#include "support/cli.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_io.h"
#include "shelf/feasibility.h"
#include "shelf/shelf_json.h"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
    return fab::test::fresh_temp_dir("shelf_" + name);
}

int run(const std::string& args) {
    return fab::test::run_fabsynth(args).code;
}

using fab::test::slurp;

std::string example(const std::string& name) {
    return std::string(FABSYNTH_SOURCE_DIR) + "/examples/shelf/" + name + ".json";
}

}  // namespace

TEST(ShelfCli, WritesEveryOutputAndTheShelfReadsBack) {
    fs::path d = temp_dir("outputs");
    ASSERT_EQ(run("shelf " + example("tv_speakers") + " -o " + (d / "out").string()), 0);
    for (const char* f : {"shelf.json", "shelf.obj", "views.png", "cutlist.csv", "cutlist.svg",
                          "report.json", "plans-1.svg", "plans-2.svg", "plans-3.svg", "plans.pdf"})
        EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
    fab::Json report = fab::read_json_file((d / "out" / "report.json").string());
    EXPECT_TRUE(report["stable"].get<bool>());
    EXPECT_EQ(report["collisions"].get<int>(), 0);
    EXPECT_EQ(report["supported_boxes"].get<int>(), 5);
    EXPECT_LT(report["wood_length_mm"].get<double>(),
              report["naive"]["wood_length_mm"].get<double>());
    fab::shelf::Shelf s = fab::shelf::read_shelf((d / "out" / "shelf.json").string());
    EXPECT_TRUE(fab::shelf::assess(s).feasible);
    EXPECT_EQ(int(s.planks.size()), report["planks"].get<int>());
    // shelf-edit reads it and writes a feasible edited shelf.
    ASSERT_EQ(run("shelf-edit " + (d / "out" / "shelf.json").string() +
                  " --move 0.length=60 --move 0.x=10 -o " + (d / "edited.json").string()),
              0);
    EXPECT_TRUE(fab::shelf::assess(fab::shelf::read_shelf((d / "edited.json").string())).feasible);
    // Options may come before the positional argument; one --move takes one value.
    ASSERT_EQ(run("shelf-edit --move 0.length=60 --move 0.x=10 " +
                  (d / "out" / "shelf.json").string() + " -o " + (d / "edited2.json").string()),
              0);
    EXPECT_EQ(slurp(d / "edited.json"), slurp(d / "edited2.json"));
    EXPECT_EQ(run("shelf-edit " + (d / "out" / "shelf.json").string() +
                  " --move 0.x=1 --bogus -o " + (d / "edited3.json").string()),
              2);
    EXPECT_FALSE(fs::exists(d / "edited3.json"));
    fs::remove_all(d);
}

TEST(ShelfCli, BadSpecsExitTwoAndLeaveNothing) {
    fs::path d = temp_dir("bad");
    const char* specs[] = {
        R"({"items": [ {"name": "a", "min": [0,0,400], "max": [100,100,500]} )",  // malformed JSON
        R"({"items": [{"name": "a", "min": [0,0,400], "max": [300,200,600]},
                      {"name": "b", "min": [100,0,450], "max": [400,200,650]}]})",       // overlap
        R"({"items": [{"name": "vase", "min": [0,0,400], "max": [300,200,600]}],
            "avoid": [{"name": "window", "min": [200,0,300], "max": [900,500,900]}]})",  // in avoid
                                                                                         // zone
        R"({"items": [{"name": "table top", "min": [0,0,400], "max": [900,800,450]}]})",     // too
                                                                                             // wide
        R"({"items": [{"name": "under", "min": [0,0,400], "max": [300,200,600]}],
            "avoid": [{"name": "floor duct", "min": [-50,-50,0], "max": [400,300,395]}]})",  // no
                                                                                             // room
                                                                                             // below
        R"({"items": []})"};
    int k = 0;
    for (const char* spec : specs) {
        fs::path f = d / ("spec" + std::to_string(k++) + ".json");
        std::ofstream(f) << spec;
        fs::path out = d / ("out" + std::to_string(k));
        auto run =
            fab::test::run_fabsynth("shelf " + f.string() + " -o " + out.string(), d / "err.txt");
        EXPECT_EQ(run.code, 2) << spec;
        EXPECT_FALSE(fs::exists(out)) << spec;
        EXPECT_EQ(run.err.rfind("fabsynth: error: ", 0), 0u) << run.err;
    }
    std::ofstream(d / "spec_named.json") << specs[2];
    fab::test::run_fabsynth(
        "shelf " + (d / "spec_named.json").string() + " -o " + (d / "o").string(), d / "err.txt");
    EXPECT_NE(slurp(d / "err.txt").find("'vase'"), std::string::npos);
    std::ofstream(d / "spec_wide.json") << specs[3];
    fab::test::run_fabsynth(
        "shelf " + (d / "spec_wide.json").string() + " -o " + (d / "o").string(), d / "err.txt");
    EXPECT_NE(slurp(d / "err.txt").find("'table top' cannot be supported"), std::string::npos);
    EXPECT_EQ(run("shelf-edit " + (d / "spec0.json").string() + " --move 0.x=1 -o " +
                  (d / "e.json").string()),
              2);
    fs::remove_all(d);
}

TEST(ShelfCli, SameSeedSameBytes) {
    fs::path d = temp_dir("seed");
    for (const char* o : {"a", "b"})
        ASSERT_EQ(run("shelf " + example("window_wall") + " --variations 3 --seed 7 -o " +
                      (d / o).string()),
                  0);
    for (const char* f :
         {"shelf.json", "views.png", "cutlist.csv", "plans.pdf", "plans-1.svg",
          "variations/01/shelf.json", "variations/01/plans.pdf", "variations/02/shelf.json",
          "variations/03/shelf.json", "variations/03/views.png"}) {
        ASSERT_TRUE(fs::exists(d / "a" / f)) << f;
        EXPECT_EQ(slurp(d / "a" / f), slurp(d / "b" / f)) << f;
    }
    fs::remove_all(d);
}

// report.json carries the search outcome and every span's sag; --material changes the modulus
// (E 3 GPa for MDF, 9 for pine: 3x the deflection per kg on the same span, MDF being heavier);
// an unknown material or an impossible wall exits 2 naming what is wrong.
TEST(ShelfCli, ReportsSagAndMaterialAndStatesImpossibility) {
    fs::path d = temp_dir("sag");
    std::ofstream(d / "one.json") << R"({"items": [
        {"name": "books", "min": [0, 0, 600], "max": [700, 200, 900], "mass_kg": 8}]})";
    ASSERT_EQ(run("shelf " + (d / "one.json").string() + " -o " + (d / "pine").string()), 0);
    ASSERT_EQ(
        run("shelf " + (d / "one.json").string() + " --material mdf -o " + (d / "mdf").string()),
        0);
    fab::Json pine = fab::read_json_file((d / "pine" / "report.json").string());
    fab::Json mdf = fab::read_json_file((d / "mdf" / "report.json").string());
    EXPECT_EQ(pine["search"]["outcome"], "greedy");
    EXPECT_EQ(mdf["material"]["name"], "mdf");
    ASSERT_FALSE(pine["sag"]["spans"].empty());
    const fab::Json& sp = pine["sag"]["spans"][0];
    EXPECT_GT(sp["deflection_mm"].get<double>(), 0);
    EXPECT_NEAR(sp["allowed_mm"].get<double>(), sp["span_mm"].get<double>() / 360, 1e-3);
    const fab::Json& sm = mdf["sag"]["spans"][0];
    ASSERT_EQ(sm["span_mm"], sp["span_mm"]);  // no prop: 1.1 mm < 1.9 mm allowed
    double expected = 9000.0 / 3000.0 * sm["load_kg"].get<double>() / sp["load_kg"].get<double>();
    EXPECT_NEAR(sm["deflection_mm"].get<double>() / sp["deflection_mm"].get<double>(), expected,
                0.01 * expected);
    EXPECT_EQ(
        run("shelf " + (d / "one.json").string() + " --material balsa -o " + (d / "x").string()),
        2);
    std::ofstream(d / "stack.json") << R"({"items": [
        {"name": "low", "min": [0, 0, 300], "max": [400, 200, 600]},
        {"name": "high", "min": [0, 0, 605], "max": [400, 200, 900]}]})";
    auto r = fab::test::run_fabsynth(
        "shelf " + (d / "stack.json").string() + " -o " + (d / "s").string(), d / "err.txt");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("no shelf exists"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'high'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "s"));
    fs::remove_all(d);
}
