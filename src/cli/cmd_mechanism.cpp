// fabsynth mechanism SCENE -o OUTDIR: a 2D mechanism (JSON or Algodoo) → printable 3D parts.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "cli/parse_args.h"
#include "core/checked.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/outputs.h"
#include "core/progress.h"
#include "mechanism/export.h"
#include "mechanism/pipeline.h"

namespace fab::cli {

namespace {

struct MechanismArgs {
    std::string scene_path, outdir, report_path, drive;
    double fit = 150, max_time = -1, csp_seconds = 30, verify_step = 2.0, sweep = 30;
    bool no_fit = false, no_verify = false;
    long seed = 0;
};

void add_options(CLI::App& app, MechanismArgs& a) {
    app.add_option("scene", a.scene_path, "scene file (.json, .phn, .phz)")->required();
    app.add_option("-o,--output", a.outdir, "output directory")->required();
    app.add_option("--fit", a.fit, "rescale so the bounding box fits a square of this side (mm)")
        ->default_val(150);
    app.add_flag("--no-fit", a.no_fit, "keep the scene's own scale");
    app.add_option("--max-time", a.max_time,
                   "simulation length limit in seconds (default: the scene's, 10 s)");
    app.add_option("--csp-seconds", a.csp_seconds,
                   "time limit of the depth CSP (best found is kept)")
        ->default_val(30);
    app.add_option("--report", a.report_path, "write the run's figures as JSON");
    app.add_flag("--no-verify", a.no_verify, "skip the 3D collision check over all frames");
    app.add_option(
           "--verify-step", a.verify_step,
           "also check poses between frames so no point moves more than this (mm; 0: frames only)")
        ->default_val(2.0);
    app.add_option("--drive", a.drive,
                   "hinge to rock back and forth when the scene has no motor: #N (N-th joint), "
                   "PART (its hinge to the background) or PART:PART (default: the first hinge to "
                   "the background)");
    app.add_option("--drive-sweep", a.sweep, "degrees each way the driven hinge rocks")
        ->default_val(30);
    app.add_option("--seed", a.seed, "accepted for uniformity; the pipeline is deterministic");
}

// The pipeline's settings from the checked options.
mechanism::PipelineParams pipeline_params(const CLI::App& app, const MechanismArgs& a) {
    checked(a.fit, {0, 10000, true}, "--fit (mm)");
    checked(a.csp_seconds, {0, 1e6, true}, "--csp-seconds");
    if (app.count("--max-time")) checked(a.max_time, {0, 600, true}, "--max-time (s)");
    checked(a.verify_step, {0, 1e4}, "--verify-step (mm)");
    checked(a.sweep, {0, 180, true}, "--drive-sweep (degrees)");
    mechanism::PipelineParams params;
    params.fit = !a.no_fit;
    params.fit_params.size_mm = a.fit;
    params.simulation.max_time = a.max_time;
    params.csp.seconds = a.csp_seconds;
    params.verify = !a.no_verify;
    params.drive.hinge = a.drive;
    params.drive.sweep_deg = a.sweep;
    params.verification.max_step = a.verify_step;
    return params;
}

void print_summary(const std::string& scene_path, const mechanism::PipelineResult& r,
                   const Json& report) {
    std::printf(
        "%s: %d parts, layers_total %d (%s), %zu inclusions, %zu layerings, collisions %d, %s, "
        "%.2f s\n",
        scene_path.c_str(), report["parts"].get<int>(), r.depth.total, r.depth.status().c_str(),
        r.graph.inclusions.size(), r.graph.layerings.size(), r.verification.collisions,
        r.watertight() ? "watertight" : "NOT watertight", r.seconds["total"].get<double>());
}

}  // namespace

int run_mechanism(const Args& args) {
    CLI::App app{
        "fabsynth mechanism: a 2D mechanism (our JSON, Algodoo .phn/.phz) → printable "
        "pre-assembled 3D parts and chassis (thesis 2.1)"};
    MechanismArgs a;
    add_options(app, a);
    if (!parse_args(app, args, "mechanism")) return 0;
    mechanism::PipelineParams params = pipeline_params(app, a);
    Outputs outputs({a.scene_path});
    const std::string dir = outputs.dir(a.outdir);
    const std::string report_file = a.report_path.empty() ? "" : outputs.file(a.report_path);

    mechanism::Scene scene = mechanism::read_scene(a.scene_path);
    Progress bar("mechanism", 7);
    params.progress = [&](const mechanism::StageEvent& e) {
        bar.set(e.index);
        bar.set_note(e.stage + (e.detail.empty() ? "" : " (after: " + e.detail + ")"));
    };
    mechanism::PipelineResult r = naming_input(
        a.scene_path, [&] { return mechanism::run_pipeline(scene, params, a.scene_path); });
    bar.finish();
    for (const std::string& w : r.warnings)
        std::fprintf(stderr, "fabsynth: warning: %s: %s\n", a.scene_path.c_str(), w.c_str());
    Json report = mechanism::report_json(r);
    report["scene"] = a.scene_path;
    auto ex = mechanism::write_outputs(r, dir, report);
    if (!ex.wrote_3mf) {
        report["note"] = "mechanism.3mf not written: " + ex.note_3mf + " (parts/*.stl are)";
        write_json_file(dir + "/report.json", report);
    }
    if (!report_file.empty()) write_json_file(report_file, report);
    outputs.commit();
    print_summary(a.scene_path, r, report);
    return 0;
}

}  // namespace fab::cli
