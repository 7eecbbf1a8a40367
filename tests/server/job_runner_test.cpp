#include "server/job_runner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "server/security.h"

using namespace fab::server;
namespace fs = std::filesystem;

namespace {

JobContext make_context() {
    JobContext ctx;
    ctx.output_dir = fs::temp_directory_path() / ("fab_runner_" + random_hex(4));
    fs::create_directories(ctx.output_dir);
    ctx.input_dir = ctx.output_dir;
    ctx.params = {{"n", 3}};
    return ctx;
}

}  // namespace

TEST(JobRunner, ReturnsFiguresProgressAndFiles) {
    JobContext ctx = make_context();
    std::vector<double> progress;
    fab::Json preview;
    RunEvents ev;
    ev.on_progress = [&](double f, const std::string&) { progress.push_back(f); };
    ev.on_preview = [&](const fab::Json& p) { preview = p; };
    RunOutcome out = run_isolated(
        [](JobContext& c) {
            int n = c.params["n"];
            for (int i = 1; i <= n; ++i) c.progress(double(i) / n, "step " + std::to_string(i));
            c.preview({{"frame", n}});
            std::ofstream(c.output("result.txt")) << "n=" << n;
            return fab::Json{{"answer", 42}};
        },
        ctx, {}, ev);
    EXPECT_TRUE(out.ok) << out.error;
    EXPECT_EQ(out.figures["answer"], 42);
    EXPECT_EQ(progress, (std::vector<double>{1.0 / 3, 2.0 / 3, 1.0}));
    EXPECT_EQ(preview["frame"], 3);
    std::ifstream in(ctx.output("result.txt"));
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "n=3");
    fs::remove_all(ctx.output_dir);
}

TEST(JobRunner, ExceptionsBecomeErrorsWithKinds) {
    JobContext ctx = make_context();
    RunOutcome a = run_isolated([](JobContext&) -> fab::Json { throw std::runtime_error("kaput"); },
                                ctx, {}, {});
    EXPECT_FALSE(a.ok);
    EXPECT_EQ(a.error_kind, "internal");
    EXPECT_EQ(a.error, "internal error: kaput");
    RunOutcome b = run_isolated(
        [](JobContext&) -> fab::Json {
            throw fab::InputError("plate.json", "field 'nelx': expected a number");
        },
        ctx, {}, {});
    EXPECT_EQ(b.error_kind, "input");
    EXPECT_EQ(b.error, "plate.json: field 'nelx': expected a number");
    fs::remove_all(ctx.output_dir);
}

TEST(JobRunner, CrashOfTheChildIsReportedNotInherited) {
    JobContext ctx = make_context();
    RunOutcome out = run_isolated([](JobContext&) -> fab::Json { std::abort(); }, ctx, {}, {});
    EXPECT_FALSE(out.ok);
    EXPECT_EQ(out.error_kind, "crash");
    EXPECT_NE(out.error.find("Aborted"), std::string::npos) << out.error;
    fs::remove_all(ctx.output_dir);
}

TEST(JobRunner, WallClockLimitKillsTheJob) {
    JobContext ctx = make_context();
    JobLimits limits;
    limits.seconds = 0.3;
    auto t0 = std::chrono::steady_clock::now();
    RunOutcome out = run_isolated(
        [](JobContext&) -> fab::Json {
            std::this_thread::sleep_for(std::chrono::seconds(20));
            return {};
        },
        ctx, limits, {});
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(out.error_kind, "timeout");
    EXPECT_EQ(out.error, "time limit of 0.3 s exceeded");
    EXPECT_LT(secs, 2.0);
    fs::remove_all(ctx.output_dir);
}

TEST(JobRunner, MemoryLimitTurnsIntoOutOfMemory) {
    JobContext ctx = make_context();
    JobLimits limits;
    limits.memory_mb = 512;
    RunOutcome out = run_isolated(
        [](JobContext&) -> fab::Json {
            std::vector<char> big(size_t(1) << 32, 1);  // 4 GiB > 512 MB
            return {{"size", big.size()}};
        },
        ctx, limits, {});
    EXPECT_EQ(out.error_kind, "memory");
    EXPECT_EQ(out.error, "out of memory (limit 512 MB)");
    fs::remove_all(ctx.output_dir);
}

TEST(JobRunner, CancelStopsARunningJob) {
    JobContext ctx = make_context();
    RunEvents ev;
    auto t0 = std::chrono::steady_clock::now();
    ev.cancelled = [&] {
        return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(200);
    };
    RunOutcome out = run_isolated(
        [](JobContext&) -> fab::Json {
            std::this_thread::sleep_for(std::chrono::seconds(20));
            return {};
        },
        ctx, {}, ev);
    EXPECT_EQ(out.error_kind, "cancelled");
    fs::remove_all(ctx.output_dir);
}

TEST(JobRunner, ProgressBarsOnStderrBecomeProgressAndOtherTextTheLog) {
    JobContext ctx = make_context();
    std::vector<std::pair<double, std::string>> seen;
    RunEvents ev;
    ev.on_progress = [&](double f, const std::string& note) { seen.push_back({f, note}); };
    RunOutcome out = run_isolated(
        [](JobContext&) {
            std::fprintf(stderr, "loading mesh\n");
            {
                fab::Progress bar("optimising", 4);
                bar.set_note("compliance 12.5");
                bar.finish();
            }
            std::printf("wrote out.png\n");
            return fab::Json::object();
        },
        ctx, {}, ev);
    ASSERT_TRUE(out.ok) << out.error;
    ASSERT_FALSE(seen.empty());
    EXPECT_DOUBLE_EQ(seen.back().first, 1.0);
    EXPECT_EQ(seen.back().second, "optimising: compliance 12.5");
    EXPECT_NE(out.log.find("loading mesh\n"), std::string::npos);
    EXPECT_NE(out.log.find("wrote out.png\n"), std::string::npos);
    // The bar came as events through the progress sink, not as a terminal bar in the log.
    EXPECT_EQ(out.log.find("optimising"), std::string::npos) << out.log;
    EXPECT_EQ(out.log.find('\r'), std::string::npos);
    fs::remove_all(ctx.output_dir);
}

// A report's paths name files in the server's job folder, which the user never sees.
TEST(JobRunner, FiguresNameOutputFilesWithoutTheJobFolder) {
    JobContext ctx = make_context();
    ctx.input_dir = ctx.output_dir / "in";
    RunOutcome out = run_isolated(
        [](JobContext& c) {
            return fab::Json{{"output", c.output_dir.string()},
                             {"files", {c.output("parts/a.stl").string(), "plain"}},
                             {"nested", {{"input", c.input("scene.json").string()}}}};
        },
        ctx, {}, {});
    ASSERT_TRUE(out.ok) << out.error;
    EXPECT_EQ(out.figures["output"], ".");
    EXPECT_EQ(out.figures["files"], (fab::Json{"parts/a.stl", "plain"}));
    EXPECT_EQ(out.figures["nested"]["input"], "scene.json");
    EXPECT_EQ(out.figures.dump().find(ctx.output_dir.string()), std::string::npos);
    fs::remove_all(ctx.output_dir);
}

// A command's live partial result (fab::send_preview) reaches on_preview as JSON.
TEST(JobRunner, CommandPreviewsBecomeTheJobsPreview) {
    JobContext ctx = make_context();
    std::vector<fab::Json> seen;
    RunEvents ev;
    ev.on_preview = [&](const fab::Json& p) { seen.push_back(p); };
    RunOutcome out = run_isolated(
        [](JobContext&) {
            if (!fab::preview_wanted()) throw std::runtime_error("no preview sink in the job");
            for (int i = 1; i <= 3; ++i)
                fab::send_preview(fab::Json{{"iteration", i}, {"densities", {0.5, 1}}}.dump());
            return fab::Json::object();
        },
        ctx, {}, ev);
    ASSERT_TRUE(out.ok) << out.error;
    ASSERT_EQ(seen.size(), 3u);
    EXPECT_EQ(seen.back()["iteration"], 3);
    EXPECT_EQ(seen.back()["densities"], (fab::Json{0.5, 1}));
    EXPECT_FALSE(fab::preview_wanted());  // only inside the job's process
    fs::remove_all(ctx.output_dir);
}
