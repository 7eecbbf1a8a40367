// fabsynth-jobs: mechanism
// The Mechanism tab: a 2D scene (an uploaded .json/.phn/.phz or a scene object) through
// `fabsynth mechanism`: parts/*.stl, mechanism.3mf, frames.json (animated by the page), layout.svg.
// `mechanism-preview` reads the same scene, drives and fits it as the pipeline does and simulates
// a few seconds: preview.json, the 2D outlines and their motion, shown before "Make parts".
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/json_io.h"
#include "mechanism/analysis.h"
#include "mechanism/drive.h"
#include "mechanism/fit.h"
#include "mechanism/scene.h"
#include "mechanism/simulation.h"
#include "server/pipeline.h"

namespace fab::server {

namespace {

std::string scene_input(JobContext& ctx) {
    std::string scene;
    for (const char* ext : {".json", ".phn", ".phz"})
        if (scene.empty()) scene = ctx.first_input(ext);
    if (scene.empty()) {
        if (!ctx.params.contains("scene") || !ctx.params["scene"].is_object())
            throw InputError("params",
                             "give 'scene' (an object) or upload a .json/.phn/.phz scene");
        scene = ctx.write_input_json("scene.json", ctx.params["scene"]);
    }
    return scene;
}

double fit_param(const JobContext& ctx) {
    if (!ctx.params.contains("fit")) return 150;
    if (!ctx.params["fit"].is_number() || !(ctx.params["fit"].get<double>() > 0) ||
        ctx.params["fit"].get<double>() > 10000)
        throw InputError("params", "'fit' must be a positive number of mm (at most 10000)");
    return ctx.params["fit"].get<double>();
}

double round4(double v) {
    return std::round(v * 1e4) / 1e4;
}

// Each shown part's outline in its frame-0 world placement, its pose per frame ([x, y, deg]),
// the joints' anchors.
Json preview_json(const mechanism::Scene& scene, const mechanism::Simulation& sim) {
    Json parts = Json::array(), joints = Json::array(), frames = Json::array();
    for (const mechanism::Part& p : scene.parts) {
        Json paths = Json::array();
        for (const Path& path : mechanism::transformed(p.shape, p.pose)) {
            Json pts = Json::array();
            for (const Vec2& v : path) pts.push_back({round4(v.x), round4(v.y)});
            paths.push_back(pts);
        }
        parts.push_back(
            {{"name", p.name}, {"static", p.is_static}, {"hidden", p.hidden}, {"paths", paths}});
    }
    for (const mechanism::Joint& j : scene.joints)
        joints.push_back({{"anchor", {round4(j.anchor.x), round4(j.anchor.y)}},
                          {"a", j.a},
                          {"b", j.b},
                          {"motor", j.motor.on}});
    for (const mechanism::Frame& f : sim.frames) {
        Json poses = Json::array();
        for (const mechanism::Pose& p : f.poses)
            poses.push_back(
                {round4(p.position.x), round4(p.position.y), round4(p.angle * 180 / M_PI)});
        frames.push_back({{"t", round4(f.time)}, {"pose", poses}});
    }
    return {{"parts", parts},
            {"joints", joints},
            {"frequency_hz", 60},
            {"frames", frames},
            {"pose_format", "[x_mm, y_mm, angle_deg] of each part's frame, world coordinates"}};
}

// The scene as "Make parts" would simulate it (drive, fit, static anchors), for `seconds` at most.
Json run_mechanism_preview_job(JobContext& ctx) {
    const std::string file = scene_input(ctx);
    double seconds = 3;
    if (ctx.params.contains("seconds")) {
        const Json& v = ctx.params["seconds"];
        if (!v.is_number() || !(v.get<double>() > 0) || v.get<double>() > 10)
            throw InputError("params", "'seconds' must be a number in (0, 10]");
        seconds = v.get<double>();
    }
    mechanism::Scene scene = mechanism::read_scene(file);
    std::vector<std::string> warnings = scene.warnings;
    if (std::string d = mechanism::drive_scene(scene, {}, file); !d.empty()) warnings.push_back(d);
    mechanism::fit_scene(scene, {fit_param(ctx)});
    mechanism::anchor_static_parts(scene);
    mechanism::SimulationParams sp;
    sp.max_time = std::min(seconds, scene.max_time);
    sp.min_recurrence_s = 1e9;  // the preview shows the first seconds whether or not they repeat
    if (ctx.progress)
        ctx.progress(0.1, "simulating " + std::to_string(int(std::ceil(sp.max_time))) + " s");
    mechanism::Simulation sim = mechanism::simulate(scene, sp);
    write_json_file(ctx.output("preview.json").string(), preview_json(scene, sim));
    int shown = int(std::count_if(scene.parts.begin(), scene.parts.end(),
                                  [](const mechanism::Part& p) { return !p.hidden; }));
    return {{"parts", shown},
            {"joints", scene.joints.size()},
            {"frames", sim.frames.size()},
            {"simulated_s", sim.frames.empty() ? 0.0 : round4(sim.frames.back().time)},
            {"warnings", warnings}};
}

Json run_mechanism_job(JobContext& ctx) {
    std::string scene = scene_input(ctx);
    std::string out = ctx.output_dir.string();
    std::vector<std::string> args = {"mechanism", scene,      "-o",
                                     out,         "--report", out + "/report.json"};
    if (ctx.params.contains("fit")) {
        fit_param(ctx);
        args.insert(args.end(), {"--fit", ctx.params["fit"].dump()});
    }
    ctx.run(args);
    return ctx.read_output_json("report.json");
}

}  // namespace

void register_jobs_mechanism(Registry& r) {
    r.add({"mechanism",
           "Mechanism",
           run_mechanism_job,
           Json{{"fit", 150}},
           {"mechanism/fourbar.json", "mechanism/crank_slider.json"}});
    r.add({"mechanism-preview",
           "Mechanism preview",
           run_mechanism_preview_job,
           Json{{"fit", 150}},
           {}});
}

}  // namespace fab::server
