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

int run_mechanism(const Args& args) {
    CLI::App app{
        "fabsynth mechanism: a 2D mechanism (our JSON, Algodoo .phn/.phz) → printable "
        "pre-assembled "
        "3D parts and chassis (thesis 2.1)"};
    std::string scene_path, outdir, report_path;
    double fit = 150, max_time = -1, csp_seconds = 30;
    bool no_fit = false, no_verify = false;
    long seed = 0;
    app.add_option("scene", scene_path, "scene file (.json, .phn, .phz)")->required();
    app.add_option("-o,--output", outdir, "output directory")->required();
    app.add_option("--fit", fit, "rescale so the bounding box fits a square of this side (mm)")
        ->default_val(150);
    app.add_flag("--no-fit", no_fit, "keep the scene's own scale");
    app.add_option("--max-time", max_time,
                   "simulation length limit in seconds (default: the scene's, 10 s)");
    app.add_option("--csp-seconds", csp_seconds, "time limit of the depth CSP (best found is kept)")
        ->default_val(30);
    app.add_option("--report", report_path, "write the run's figures as JSON");
    app.add_flag("--no-verify", no_verify, "skip the 3D collision check over all frames");
    double verify_step = 2.0;
    app.add_option(
           "--verify-step", verify_step,
           "also check poses between frames so no point moves more than this (mm; 0: frames only)")
        ->default_val(2.0);
    std::string drive;
    app.add_option("--drive", drive,
                   "hinge to rock back and forth when the scene has no motor: #N (N-th joint), "
                   "PART (its hinge to "
                   "the background) or PART:PART (default: the first hinge to the background)");
    double sweep = 30;
    app.add_option("--drive-sweep", sweep, "degrees each way the driven hinge rocks")
        ->default_val(30);
    app.add_option("--seed", seed, "accepted for uniformity; the pipeline is deterministic");
    if (!parse_args(app, args, "mechanism")) return 0;
    checked(fit, {0, 10000, true}, "--fit (mm)");
    checked(csp_seconds, {0, 1e6, true}, "--csp-seconds");
    if (app.count("--max-time")) checked(max_time, {0, 600, true}, "--max-time (s)");
    checked(verify_step, {0, 1e4}, "--verify-step (mm)");
    Outputs outputs({scene_path});
    const std::string dir = outputs.dir(outdir);
    const std::string report_file = report_path.empty() ? "" : outputs.file(report_path);

    mechanism::Scene scene = mechanism::read_scene(scene_path);
    mechanism::PipelineParams params;
    params.fit = !no_fit;
    params.fit_params.size_mm = fit;
    params.simulation.max_time = max_time;
    params.csp.seconds = csp_seconds;
    params.verify = !no_verify;
    params.drive.hinge = drive;
    checked(sweep, {0, 180, true}, "--drive-sweep (degrees)");
    params.drive.sweep_deg = sweep;
    params.verification.max_step = verify_step;
    Progress bar("mechanism", 7);
    params.progress = [&](const mechanism::StageEvent& e) {
        bar.set(e.index);
        bar.set_note(e.stage + (e.detail.empty() ? "" : " (after: " + e.detail + ")"));
    };
    mechanism::PipelineResult r = naming_input(
        scene_path, [&] { return mechanism::run_pipeline(scene, params, scene_path); });
    bar.finish();
    for (const std::string& w : r.warnings)
        std::fprintf(stderr, "fabsynth: warning: %s: %s\n", scene_path.c_str(), w.c_str());
    Json report = mechanism::report_json(r);
    report["scene"] = scene_path;
    auto ex = mechanism::write_outputs(r, dir, report);
    if (!ex.wrote_3mf) {
        report["note"] = "mechanism.3mf not written: " + ex.note_3mf + " (parts/*.stl are)";
        write_json_file(dir + "/report.json", report);
    }
    if (!report_file.empty()) write_json_file(report_file, report);
    outputs.commit();
    std::printf(
        "%s: %d parts, layers_total %d (%s), %zu inclusions, %zu layerings, collisions %d, %s, "
        "%.2f "
        "s\n",
        scene_path.c_str(), report["parts"].get<int>(), r.depth.total, r.depth.status().c_str(),
        r.graph.inclusions.size(), r.graph.layerings.size(), r.verification.collisions,
        r.watertight() ? "watertight" : "NOT watertight", r.seconds["total"].get<double>());
    return 0;
}

}  // namespace fab::cli
