// Property test over seeded random mechanisms (mechanism/scene_generator.h): every scene of every
// family goes through the whole pipeline and must come out printable: no error, no collision in
// any checked pose, watertight parts, a chassis in one piece. bench/mechanism_sweep.cpp runs the
// same check on 2000 scenes.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "core/error.h"
#include "mechanism/layered_mesh.h"
#include "mechanism/pipeline.h"
#include "mechanism/scene_generator.h"
#include "mechanism_properties.h"

using namespace fab;
using namespace fab::mechanism;

TEST(GeneratedScenes, EveryFamilyComesOutPrintable) {
    // Scenes per family: the heavy ones (gears: long sweeps of toothed outlines; 50+ parts)
    // fewer, so that the whole test takes a few minutes on 2 cores. FABSYNTH_SCENES scales it.
    const char* env = std::getenv("FABSYNTH_SCENES");
    const double scale = env ? std::atof(env) : 1.0;
    struct Job {
        std::string family;
        std::uint64_t seed;
    };
    std::vector<Job> jobs;
    for (const std::string& f : generator_families()) {
        const bool heavy = f == "scissor_lift" || f == "mix", gears = f.rfind("gear", 0) == 0;
        const int n = static_cast<int>(scale * (heavy ? 2 : gears ? 5 : 27));
        for (int s = 0; s < n; ++s) jobs.push_back({f, static_cast<std::uint64_t>(s)});
    }
    if (scale >= 1.0) {
        EXPECT_GE(jobs.size(), 200u);
    }
    std::mutex mutex;
    std::vector<std::string> failures;
    int parts_max = 0;
    tbb::parallel_for(size_t(0), jobs.size(), [&](size_t k) {
        const Job& job = jobs[k];
        const std::string what = job.family + " seed " + std::to_string(job.seed);
        std::string problem;
        int parts = 0;
        try {
            Scene scene = parse_scene_json(generate_scene(job.family, job.seed).dump(), what);
            PipelineResult r = run_pipeline(scene, fast_pipeline_params(), what);
            problem = printable_problem(r);
            parts = static_cast<int>(r.solids.size());
        } catch (const std::exception& e) {
            problem = std::string("error: ") + e.what();
        }
        std::lock_guard<std::mutex> lock(mutex);
        parts_max = std::max(parts_max, parts);
        if (!problem.empty()) failures.push_back(what + ": " + problem);
    });
    std::printf("%zu generated scenes, %zu failed, largest %d solids\n", jobs.size(),
                failures.size(), parts_max);
    for (const std::string& f : failures) std::printf("FAILED %s\n", f.c_str());
    EXPECT_EQ(failures.size(), 0u);
    if (scale >= 1.0) {
        EXPECT_GE(parts_max, 50);
    }
}

namespace {

// The scene with every length multiplied by k (our JSON: bars, widths, boxes, centres, anchors).
Json scaled(Json scene, double k) {
    auto point = [&](Json& p) {
        p = Json::array({p[0].get<double>() * k, p[1].get<double>() * k});
    };
    for (Json& part : scene["parts"]) {
        if (part.contains("bar")) point(part["bar"][0]), point(part["bar"][1]);
        if (part.contains("width")) part["width"] = part["width"].get<double>() * k;
        if (part.contains("box")) point(part["box"]);
        if (part.contains("center")) point(part["center"]);
    }
    for (Json& j : scene["joints"]) point(j["anchor"]);
    return scene;
}

}  // namespace

// A mechanism drawn in metres or in micrometres is the same mechanism: fitted to the print size,
// it comes out printable with the same parts and layers.
TEST(GeneratedScenes, ScalesFromMillimetresToMetres) {
    const Json base = generate_scene("fourbar", 7);
    std::vector<int> layers;
    for (double k : {1.0, 0.001, 10.0}) {
        const std::string what = "fourbar x" + std::to_string(k);
        Scene scene = parse_scene_json(scaled(base, k).dump(), what);
        PipelineResult r = run_pipeline(scene, fast_pipeline_params(), what);
        EXPECT_EQ(printable_problem(r), "") << what;
        EXPECT_EQ(r.solids.size(), 5u) << what;
        layers.push_back(r.depth.total);
    }
    EXPECT_EQ(layers[1], layers[0]);
    EXPECT_EQ(layers[2], layers[0]);
}

// The chassis check counts solid pieces (MeshCheck::pieces): a block with a sealed cavity (a static
// part enclosed in the chassis leaves one) has two shells but is one piece; two blocks apart are
// two.
TEST(GeneratedScenes, SealedCavityIsNoPieceOfItsOwn) {
    auto square = [](double x0, double y0, double side) {
        return Paths{{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}};
    };
    const Paths outer = square(0, 0, 20), hollow = difference(outer, square(5, 5, 10));
    const std::vector<Slab> sealed{{0, 2, outer}, {2, 4, hollow}, {4, 6, outer}};
    const Mesh m = layered_mesh(sealed);
    ASSERT_TRUE(check_mesh(m).watertight());
    EXPECT_EQ(check_mesh(m).parts, 2);
    EXPECT_EQ(check_mesh(m).pieces, 1);
    const Paths two = unite(square(0, 0, 10), square(20, 0, 10));
    const Mesh apart = layered_mesh({{0, 2, two}});
    EXPECT_EQ(check_mesh(apart).pieces, 2);
}
