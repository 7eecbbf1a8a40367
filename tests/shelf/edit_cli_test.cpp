// `fabsynth shelf-edit` end to end: its cut list is `fabsynth shelf`'s for the same shelf and
// follows the edit; item moves and resizes; bad edits exit 2 leaving nothing; reruns are
// byte-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "core/json_io.h"
#include "shelf/feasibility.h"
#include "shelf/shelf_json.h"
#include "support/cli.h"

namespace fs = std::filesystem;
using fab::test::slurp;

namespace {

int run(const std::string& args, const fs::path& err = {}) {
    return fab::test::run_fabsynth(args, err).code;
}

// plank id → piece length of a cut list CSV (stock_plank,piece,plank_id,length_mm,offset_mm).
std::map<int, double> pieces(const std::string& csv) {
    std::map<int, double> out;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::istringstream f(line);
        std::string bar, piece, id, len;
        std::getline(f, bar, ',');
        std::getline(f, piece, ',');
        std::getline(f, id, ',');
        std::getline(f, len, ',');
        out[std::stoi(id)] = std::stod(len);
    }
    return out;
}

class ShelfEditCli : public ::testing::Test {
  protected:
    fs::path d = fab::test::fresh_temp_dir("shelf_edit_cli");
    std::string shelf = (d / "s" / "shelf.json").string();
    void SetUp() override {
        ASSERT_EQ(run("shelf " + std::string(FABSYNTH_SOURCE_DIR) +
                      "/examples/shelf/books_three_levels.json -o " + (d / "s").string()),
                  0);
    }
    void TearDown() override { fs::remove_all(d); }
    std::string edit(const std::string& edits, const std::string& stem) {
        const std::string p = (d / stem).string();
        EXPECT_EQ(run("shelf-edit " + shelf + " " + edits + " -o " + p + ".json --cutlist-csv " +
                      p + ".csv --cutlist-svg " + p + ".svg --report " + p + ".report.json"),
                  0);
        return p;
    }
};

}  // namespace

TEST_F(ShelfEditCli, ANullEditWritesTheShelfCommandsCutList) {
    std::string p = edit("--move 0.x=0", "null");
    EXPECT_EQ(slurp(p + ".csv"), slurp(d / "s" / "cutlist.csv"));
    EXPECT_EQ(slurp(p + ".svg"), slurp(d / "s" / "cutlist.svg"));
    fab::Json r = fab::read_json_file(p + ".report.json");
    fab::Json s = fab::read_json_file((d / "s" / "report.json").string());
    EXPECT_EQ(r["stock_planks"], s["stock_planks"]);
    EXPECT_EQ(r["waste_percent"], s["waste_percent"]);
}

TEST_F(ShelfEditCli, TheCutListFollowsTheEditedShelf) {
    std::string p =
        edit("--move 0.length=40 --move-item novels.x=-30 --resize-item '#2.z=10'", "e");
    fab::shelf::Shelf s = fab::shelf::read_shelf(p + ".json");
    EXPECT_TRUE(fab::shelf::assess(s).feasible);
    std::map<int, double> cut = pieces(slurp(p + ".csv"));
    ASSERT_EQ(cut.size(), s.planks.size());
    for (const auto& pl : s.planks) EXPECT_NEAR(cut[pl.id], pl.length, 0.05) << pl.id;
    EXPECT_NE(slurp(p + ".csv"), slurp(d / "s" / "cutlist.csv"));  // plank 0 grew
    // The same edits again: the same bytes.
    std::string q =
        edit("--move 0.length=40 --move-item novels.x=-30 --resize-item '#2.z=10'", "e2");
    for (const char* ext : {".json", ".csv", ".svg"})
        EXPECT_EQ(slurp(p + ext), slurp(q + ext)) << ext;
}

TEST_F(ShelfEditCli, BadEditsExitTwoWithOneLineAndLeaveNothing) {
    for (const char* bad :
         {"--move-item nobody.x=5", "--move-item novels.w=5", "--resize-item novels.x=-900",
          "--move-item novels.x=", "--move 99.x=1", ""}) {
        fs::path out = d / "bad";
        fs::path err = d / "err.txt";
        EXPECT_EQ(run("shelf-edit " + shelf + " " + bad + " -o " + (out.string() + ".json") +
                          " --cutlist-csv " + out.string() + ".csv",
                      err),
                  2)
            << bad;
        std::string e = slurp(err);
        EXPECT_EQ(e.rfind("fabsynth: error: ", 0), 0u) << e;
        EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
        EXPECT_FALSE(fs::exists(out.string() + ".json")) << bad;
        EXPECT_FALSE(fs::exists(out.string() + ".csv")) << bad;
    }
}

// A 20 kg box on an MDF plank that passes at 518 mm: widened by 500 mm its span would sag about
// eight times as much (beam formula, L^3), past span/360; the finished edit props it.
TEST(ShelfEditSag, AnEditThatMakesASpanSagGetsAProp) {
    fs::path d = fab::test::fresh_temp_dir("shelf_edit_sag");
    const std::string spec = (d / "spec.json").string();
    fab::write_json_file(spec, fab::Json::parse(R"({"material": "mdf", "items": [{"name": "books",
        "min": [0, 0, 600], "max": [500, 200, 900], "mass_kg": 20}]})"));
    ASSERT_EQ(run("shelf " + spec + " -o " + (d / "s").string()), 0);
    fab::Json before = fab::read_json_file((d / "s" / "report.json").string());
    ASSERT_TRUE(before["sag"]["ok"].get<bool>());
    const std::string p = (d / "e").string();
    ASSERT_EQ(run("shelf-edit " + (d / "s" / "shelf.json").string() +
                  " --resize-item books.x=500 -o " + p + ".json --report " + p + ".report.json"),
              0);
    fab::Json r = fab::read_json_file(p + ".report.json");
    EXPECT_TRUE(r["reached"].get<bool>());
    EXPECT_GE(r["sag_pillars"].get<int>(), 1);
    EXPECT_TRUE(r["sag"]["ok"].get<bool>()) << r["sag"].dump();
    for (const auto& span : r["sag"]["spans"])
        EXPECT_LE(span["deflection_mm"].get<double>(), span["allowed_mm"].get<double>());
    EXPECT_TRUE(fab::shelf::assess(fab::shelf::read_shelf(p + ".json")).feasible);
    fs::remove_all(d);
}
