// End to end through the `fabsynth` binary: outputs parsed back, bad specs exit 2 without
// leaving files, same seed gives the same bytes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/json_io.h"
#include "shelf/feasibility.h"
#include "shelf/shelf_json.h"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() /
                 ("fabsynth_shelf_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

int run(const std::string& args) {
    std::string cmd = std::string(FABSYNTH_BINARY) + " " + args + " > /dev/null 2>&1";
    int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string example(const std::string& name) {
    return std::string(FABSYNTH_SOURCE_DIR) + "/examples/shelf/" + name + ".json";
}

}  // namespace

TEST(ShelfCli, WritesEveryOutputAndTheShelfReadsBack) {
    fs::path d = temp_dir("outputs");
    ASSERT_EQ(run("shelf " + example("tv_speakers") + " -o " + (d / "out").string()), 0);
    for (const char* f :
         {"shelf.json", "shelf.obj", "views.png", "cutlist.csv", "cutlist.svg", "report.json"})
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
        std::string cmd = std::string(FABSYNTH_BINARY) + " shelf " + f.string() + " -o " +
                          out.string() + " 2>" + (d / "err.txt").string();
        int rc = std::system(cmd.c_str());
        EXPECT_EQ(WEXITSTATUS(rc), 2) << spec;
        EXPECT_FALSE(fs::exists(out)) << spec;
        std::string err = slurp(d / "err.txt");
        EXPECT_EQ(err.rfind("fabsynth: error: ", 0), 0u) << err;
    }
    std::ofstream(d / "spec_named.json") << specs[2];
    std::system((std::string(FABSYNTH_BINARY) + " shelf " + (d / "spec_named.json").string() +
                 " -o " + (d / "o").string() + " 2>" + (d / "err.txt").string())
                    .c_str());
    EXPECT_NE(slurp(d / "err.txt").find("'vase'"), std::string::npos);
    std::ofstream(d / "spec_wide.json") << specs[3];
    std::system((std::string(FABSYNTH_BINARY) + " shelf " + (d / "spec_wide.json").string() +
                 " -o " + (d / "o").string() + " 2>" + (d / "err.txt").string())
                    .c_str());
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
         {"shelf.json", "views.png", "cutlist.csv", "variations/01/shelf.json",
          "variations/02/shelf.json", "variations/03/shelf.json", "variations/03/views.png"}) {
        ASSERT_TRUE(fs::exists(d / "a" / f)) << f;
        EXPECT_EQ(slurp(d / "a" / f), slurp(d / "b" / f)) << f;
    }
    fs::remove_all(d);
}
