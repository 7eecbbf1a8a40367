// fabsynth supports MESH... -o points.json [settings options] [--report R.json]
// Support points of thesis 1.7.1 (Algorithm 1) on the toolpaths of the sliced model.
#include <cstdio>

#include "cli/commands.h"
#include "cli/slice_args.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/outputs.h"
#include "slicer/slice_pipeline.h"

namespace fab::cli {

int run_supports(const Args& args) {
    SliceArgs a = parse_slice_args(args, "supports");
    if (a.help) {
        std::printf(
            "usage: fabsynth supports MESH[:EXTRUDER]... -o POINTS.json [options]\n\n"
            "Slices the model without support and lists the points that need support (thesis\n"
            "1.7.1, Algorithm 1: nozzle-disk coverage against the layer below, 50 %% rule on\n"
            "0.05 mm images, segments resampled at 5 mm, cancelling distance 2 mm).\n"
            "Output JSON: {\"points\": [[x,y,z],...], \"per_layer\": [n0, n1, ...], \"layers\": "
            "N}\n\n"
            "options: -o FILE, --report FILE.json, --config FILE, --set KEY=VALUE, --no-center\n");
        print_settings_help();
        return 0;
    }
    if (a.meshes.empty())
        throw InputError("", "supports: no mesh given (see fabsynth supports --help)");
    if (a.output.empty()) throw InputError("", "supports: -o POINTS.json is required");
    Outputs outputs(slice_inputs(a));
    const std::string points_path = outputs.file(a.output);
    const std::string report_path = a.report.empty() ? "" : outputs.file(a.report);
    check_print_settings(a.settings.settings);
    warn_settings(a.settings);
    slicer::SliceOptions o;
    o.center = a.center;
    o.write_gcode = false;
    o.support_points = true;
    Model model = load_slice_model(a, o.source_name);
    if (a.meshes.size() == 1) o.source_name = a.meshes[0].first;
    slicer::PrintSettings s = a.settings.settings;
    s.support_material = false;
    slicer::SliceResult r =
        naming_input(a.meshes[0].first, [&] { return slicer::slice(model, s, o); });
    for (const std::string& w : r.warnings)
        std::fprintf(stderr, "fabsynth: warning: %s\n", w.c_str());
    Json j;
    j["points"] = Json::array();
    for (const Vec3& p : r.support_points) j["points"].push_back({p.x, p.y, p.z});
    j["per_layer"] = r.support_points_per_layer;
    j["layers"] = r.figures.layers;
    write_json_file(points_path, j);
    if (!report_path.empty()) {
        Json rep;
        rep["layers"] = r.figures.layers;
        rep["support_points"] = r.figures.support_points;
        rep["seconds"] = r.figures.seconds;
        write_json_file(report_path, rep);
    }
    outputs.commit();
    std::printf("%ld support points on %d layers\n", r.figures.support_points, r.figures.layers);
    return 0;
}

}  // namespace fab::cli
