// End to end: `fabsynth topopt` on the MBB preset and on JSON problems, reading back what it
// writes (report, DXF, SVG, result JSON), and the exit code 2 for bad problems.
#include "support/cli.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

using fab::test::slurp;

class TopoptCli : public ::testing::Test {
  protected:
    void SetUp() override {
        dir = fs::temp_directory_path() /
              ("fabsynth_topopt_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    fab::test::CliOutcome run(const std::string& args) {
        return fab::test::run_fabsynth("topopt " + args, dir / "stderr");
    }
    fs::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return dir / name;
    }
    fs::path dir;
};

const char* kCantilever = R"({
  "domain": {"width": 40, "height": 20}, "element_size": 1, "volfrac": 0.4, "max_iter": 30,
  "material": {"E": 2300, "nu": 0.35},
  "supports": [{"segment": [[0, 0], [0, 20]], "fix": "xy"}],
  "loads": [{"point": [40, 10], "force": [0, -10]}]
})";

}  // namespace

TEST_F(TopoptCli, MbbPresetReproducesTop88AndWritesEverything) {
    fs::path out = dir / "out", report = dir / "r.json";
    fab::test::CliOutcome r =
        run("--preset mbb --nelx 60 --nely 20 --volfrac 0.5 --penal 3 --rmin 1.5 --filter "
            "sensitivity --report " +
            report.string() + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    auto rep = nlohmann::json::parse(slurp(report));
    EXPECT_NEAR(rep["compliance"].get<double>(), 203.1925, 203.1925 * 0.005);
    EXPECT_NEAR(rep["iterations"].get<int>(), 94, 5);
    EXPECT_NEAR(rep["volume_fraction"].get<double>(), 0.5, 1e-3);
    EXPECT_GT(rep["seconds"]["total"].get<double>(), 0.0);
    EXPECT_TRUE(rep["connected"].get<bool>());
    auto res = nlohmann::json::parse(slurp(out / "result.json"));
    EXPECT_EQ(res["densities"].size(), 1200u);
    EXPECT_EQ(res["compliance_history"].size(), rep["iterations"].get<size_t>());
    std::string dxf = slurp(out / "outline.dxf"), svg = slurp(out / "outline.svg");
    EXPECT_NE(dxf.find("AC1009"), std::string::npos);
    EXPECT_NE(dxf.find("\nPOLYLINE\n"), std::string::npos);
    EXPECT_EQ(dxf.find("SPLINE"), std::string::npos);
    EXPECT_NE(svg.find("width=\"60mm\""), std::string::npos);
    std::string png = slurp(out / "density.png");
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(TopoptCli, LiveFileHoldsTheDensitiesOfTheLatestSnapshot) {
    fs::path out = dir / "out", live = dir / "live.json";
    fab::test::CliOutcome r = run(write("p.json", kCantilever).string() + " --live " +
                                  live.string() + " --live-every 7 -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(slurp(live));
    EXPECT_EQ(j["iteration"].get<int>(), 28);  // 30 iterations: the last multiple of 7
    EXPECT_EQ(j["nelx"].get<int>(), 40);
    EXPECT_EQ(j["nely"].get<int>(), 20);
    ASSERT_EQ(j["densities"].size(), 800u);
    double mean = 0;
    for (double v : j["densities"]) mean += v;
    EXPECT_NEAR(mean / 800, 0.4, 0.01);  // the volume constraint holds at every iteration
    EXPECT_FALSE(fs::exists(live.string() + ".tmp." + std::to_string(::getpid())));
}

TEST_F(TopoptCli, JsonProblemRuns) {
    fs::path out = dir / "out", report = dir / "r.json";
    fab::test::CliOutcome r = run(write("p.json", kCantilever).string() + " --report " +
                                  report.string() + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    auto rep = nlohmann::json::parse(slurp(report));
    EXPECT_EQ(rep["iterations"].get<int>(), 30);
    EXPECT_NEAR(rep["volume_fraction"].get<double>(), 0.4, 2e-3);
    EXPECT_TRUE(rep["connected"].get<bool>());
    EXPECT_TRUE(fs::exists(out / "outline.dxf"));
}

TEST_F(TopoptCli, BundledExamplesParse) {
    for (const char* name : {"bracket", "bridge"}) {
        fs::path out = dir / name;
        fab::test::CliOutcome r = run(std::string(FABSYNTH_SOURCE_DIR) + "/examples/topopt/" +
                                      name + ".json --max-iter 3 -o " + out.string());
        EXPECT_EQ(r.code, 0) << name << ": " << r.err;
        EXPECT_TRUE(fs::exists(out / "density.png")) << name;
    }
}

TEST_F(TopoptCli, BadProblemsExitTwoWithOneLineAndNoOutput) {
    struct Case {
        std::string json, needle;
    };
    std::string base = kCantilever;
    auto with = [&](const std::string& from, const std::string& to) {
        std::string s = base;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    std::vector<Case> cases = {
        {"{ \"domain\": ", "JSON syntax error"},
        {with(R"("supports": [{"segment": [[0, 0], [0, 20]], "fix": "xy"}],)", ""), "no supports"},
        {with("[40, 10]", "[45, 10]"), "outside the domain"},
        {with("\"volfrac\": 0.4", "\"volfrac\": 1.5"), "volume fraction"},
        {with("\"volfrac\": 0.4", "\"volfrac\": 0"), "volume fraction"},
        {with(R"("fix": "xy")", R"("fix": "x")"), "vertically"},
        {with("\"domain\": {\"width\": 40", "\"domain\": {\"width\": \"wide\""), "domain.width"},
    };
    for (size_t k = 0; k < cases.size(); ++k) {
        fs::path out = dir / ("out" + std::to_string(k));
        fab::test::CliOutcome r =
            run(write("bad" + std::to_string(k) + ".json", cases[k].json).string() + " -o " +
                out.string());
        EXPECT_EQ(r.code, 2) << cases[k].needle << ": " << r.err;
        EXPECT_EQ(r.err.rfind("fabsynth: error: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(cases[k].needle), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out)) << cases[k].needle;
    }
    fab::test::CliOutcome r = run("--preset mbb --volfrac 1.5 -o " + (dir / "o").string());
    EXPECT_EQ(r.code, 2) << r.err;
    r = run("--preset bridge -o " + (dir / "o").string());
    EXPECT_EQ(r.code, 2) << r.err;
    r = run("--preset mbb --filter blur -o " + (dir / "o").string());
    EXPECT_EQ(r.code, 2) << r.err;
    r = run("--preset mbb --solver multigrid -o " + (dir / "o").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--solver must be auto, cholmod, mgcg or eigen"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST_F(TopoptCli, MgcgSolverGivesTheCholmodFigures) {
    std::string a = (dir / "a").string(), b = (dir / "b").string();
    const std::string mbb = "--preset mbb --nelx 60 --nely 20 --filter density --max-iter 20 ";
    ASSERT_EQ(run(mbb + "--solver mgcg --report " + a + ".json -o " + a).code, 0);
    ASSERT_EQ(run(mbb + "--solver cholmod --report " + b + ".json -o " + b).code, 0);
    auto compliance = [](const std::string& file) {
        std::string text = slurp(file);
        auto at = text.find("\"compliance\"");
        return at == std::string::npos ? -1.0 : std::stod(text.substr(text.find(':', at) + 1));
    };
    const double ca = compliance(a + ".json"), cb = compliance(b + ".json");
    EXPECT_GT(cb, 0);
    EXPECT_NEAR(ca, cb, 1e-6 * cb);
    EXPECT_NE(slurp(a + ".json").find("\"solver\": \"mgcg\""), std::string::npos);
    EXPECT_NE(slurp(b + ".json").find("\"solver\": \"cholmod\""), std::string::npos);
}

TEST_F(TopoptCli, HostileJsonGetsExitTwoNeverACrash) {
    const std::string d = R"("domain": {"width": 10, "height": 10})";
    const std::string ok =
        R"("supports": [{"segment": [[0, 0], [0, 10]]}], "loads": [{"point": [10, 5], "force": [0, 1]}])";
    auto obj = [](std::initializer_list<std::string> parts) {  // "{" part, part, ... "}"
        std::string s = "{";
        for (const std::string& x : parts) s += (s.size() > 1 ? ", " : "") + x;
        return s += "}";
    };
    std::string more_loads = ok;
    more_loads.pop_back();
    more_loads += R"(, {"point": [1, 1], "force": [0, 1], "case": 2.5}])";
    const std::vector<std::string> bad = {
        "",
        "[]",
        R"({"domain": {"width": 1e308, "height": 1}})",
        R"({"domain": [10, 10]})",
        obj({d, R"("supports": "abc")"}),
        obj({d, R"("supports": [{"point": [0, 0]}], "loads": [{"point": [1, 1]}])"}),
        obj({d, ok, R"("passive": [{"type": 3, "rect": [[0, 0], [1, 1]]}])"}),
        obj({d, ok, R"("passive": [{"type": "void", "rect": [[0, 0]]}])"}),
        obj({d, ok, R"("element_size": 0)"}),
        obj({d, ok, R"("max_iter": 1e12)"}),
        obj({d, ok, R"("filter": 7)"}),
        obj({d, R"("supports": [{"point": [0, 0], "fix": "z"}])"}),
        obj({d, R"("supports": [{"point": ["a", 0]}])"}),
        obj({d, more_loads}),
        obj({d, ok, R"("material": {"nu": 0.5})"}),
        obj({d, ok, R"("volfrac_schedule": [0.3, "x"])"}),
    };
    for (size_t k = 0; k < bad.size(); ++k) {
        const std::string id = std::to_string(k);  // (not "o" + to_string: GCC 12 -Wrestrict noise)
        fs::path out = dir / ("o" + id);
        fab::test::CliOutcome r =
            run(write("h" + id + ".json", bad[k]).string() + " -o " + out.string());
        EXPECT_EQ(r.code, 2) << bad[k] << "\n" << r.err;
        EXPECT_EQ(r.err.rfind("fabsynth: error: ", 0), 0u) << bad[k] << "\n" << r.err;
        EXPECT_FALSE(fs::exists(out)) << bad[k];
    }
    // The good core of those files does run.
    fab::test::CliOutcome r = run(write("good.json", obj({d, ok, R"("max_iter": 2)"})).string() +
                                  " -o " + (dir / "good").string());
    EXPECT_EQ(r.code, 0) << r.err;
}
