// The built-in job functions the page calls that check their params before any command runs
// (shelf-edit's edit lists) or run in the job process itself (mechanism-preview): hostile params
// are refused in the user's words, and the preview is of the scene uploaded.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/json_io.h"
#include "server/pipeline.h"
#include "support/cli.h"

using namespace fab::server;
using fab::Json;
namespace fs = std::filesystem;

namespace {

struct Job {
    fs::path dir = fab::test::fresh_temp_dir("server_jobs");
    JobContext ctx;
    Job(const Json& params, const std::vector<std::string>& examples = {}) {
        ctx.params = params;
        ctx.input_dir = dir / "in";
        ctx.output_dir = dir / "out";
        fs::create_directories(ctx.input_dir);
        fs::create_directories(ctx.output_dir);
        for (const std::string& e : examples) {
            fs::path src = fs::path(FABSYNTH_SOURCE_DIR) / "examples" / e;
            fs::copy_file(src, ctx.input_dir / src.filename());
            ctx.inputs.push_back(src.filename().string());
        }
    }
    ~Job() { fs::remove_all(dir); }
};

const Pipeline& pipeline(const std::string& name) {
    static Registry r = [] {
        Registry reg;
        register_builtin_pipelines(reg);
        return reg;
    }();
    const Pipeline* p = r.find(name);
    if (!p) throw std::runtime_error(name + " not in this build");
    return *p;
}

bool has(const std::string& name) {
    Registry r;
    register_builtin_pipelines(r);
    return r.find(name) != nullptr;
}

}  // namespace

TEST(ShelfEditJob, RefusesHostileEditListsBeforeRunningAnything) {
    if (!has("shelf-edit")) GTEST_SKIP() << "no shelf pipeline in this build";
    const Json shelf = Json::object();
    for (const Json& params :
         {Json{{"shelf", shelf}}, Json{{"shelf", shelf}, {"moves", Json::array()}},
          Json{{"shelf", shelf}, {"moves", "0.x=1"}}, Json{{"shelf", shelf}, {"item_moves", {3}}},
          Json{{"shelf", shelf}, {"item_sizes", Json::object()}},
          Json{{"shelf", shelf}, {"item_moves", Json(std::vector<std::string>(101, "#0.x=1"))}},
          Json{{"moves", {"0.x=1"}}}}) {
        Job j(params);
        EXPECT_THROW(pipeline("shelf-edit").run(j.ctx), fab::InputError) << params.dump();
    }
    // Good params reach the command (which a unit test cannot run).
    Job ok(Json{{"shelf", shelf}, {"item_moves", {"#0.x=1"}}, {"item_sizes", {"#0.z=5"}}});
    EXPECT_THROW(pipeline("shelf-edit").run(ok.ctx), fab::NotAvailable);
}

TEST(MechanismPreviewJob, PreviewsAnUploadedAlgodooScene) {
    if (!has("mechanism-preview")) GTEST_SKIP() << "no mechanism pipeline in this build";
    Job j(Json{{"fit", 150}, {"seconds", 1.5}}, {"mechanism/fourbar.phn"});
    Json f = pipeline("mechanism-preview").run(j.ctx);
    Json p = fab::read_json_file((j.ctx.output_dir / "preview.json").string());
    EXPECT_GE(f["parts"].get<int>(), 3);
    ASSERT_EQ(p["frames"].size(), f["frames"].get<size_t>());
    // 60 Hz for at most 1.5 s (the scene may be shorter).
    EXPECT_GE(p["frames"].size(), 60u);
    EXPECT_LE(p["frames"].size(), 91u);
    EXPECT_LE(f["simulated_s"].get<double>(), 1.5 + 1e-9);
    // Fitted: the shown outlines fit a 150 mm square; something moves, static parts do not.
    double lo = 1e9, hi = -1e9;
    for (const Json& part : p["parts"])
        if (!part["hidden"].get<bool>())
            for (const Json& path : part["paths"])
                for (const Json& v : path)
                    lo = std::min(lo, v[0].get<double>()), hi = std::max(hi, v[0].get<double>());
    EXPECT_LE(hi - lo, 150 + 1e-3);
    EXPECT_GT(hi - lo, 100);
    double moved = 0;
    const Json &first = p["frames"].front()["pose"], &last = p["frames"].back()["pose"];
    for (size_t k = 0; k < p["parts"].size(); ++k) {
        double d = std::hypot(last[k][0].get<double>() - first[k][0].get<double>(),
                              last[k][1].get<double>() - first[k][1].get<double>()) +
                   std::abs(last[k][2].get<double>() - first[k][2].get<double>());
        if (p["parts"][k]["static"].get<bool>()) {
            EXPECT_LT(d, 1e-6) << k;
        }
        moved = std::max(moved, d);
    }
    EXPECT_GT(moved, 1);
}

TEST(MechanismPreviewJob, RefusesHostileParams) {
    if (!has("mechanism-preview")) GTEST_SKIP() << "no mechanism pipeline in this build";
    for (const Json& params : {Json{{"seconds", 100}}, Json{{"seconds", "3"}},
                               Json{{"seconds", -1}}, Json{{"fit", -5}}, Json{{"fit", 1e300}}}) {
        Job j(params, {"mechanism/fourbar.phn"});
        EXPECT_THROW(pipeline("mechanism-preview").run(j.ctx), fab::InputError) << params.dump();
    }
    Job none(Json::object());
    EXPECT_THROW(pipeline("mechanism-preview").run(none.ctx), fab::InputError);
    Job bad(Json{{"scene", {{"parts", 5}}}});
    EXPECT_THROW(pipeline("mechanism-preview").run(bad.ctx), fab::InputError);
}
