// fabsynth slice MESH[:EXTRUDER]... -o OUT.gcode [--config F] [--set K=V]... [--report R.json]
//                 [--preview DIR] [--preview-layers 0,5,10-20] [--no-center] [--date D]
#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/slice_analyze.h"
#include "cli/slice_args.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/outputs.h"
#include "core/progress.h"
#include "slicer/cleancolor/cc_preview.h"
#include "slicer/gcode_reader.h"
#include "slicer/preview.h"
#include "slicer/slice_pipeline.h"

namespace fab::cli {

namespace {

std::vector<int> parse_layer_list(const std::string& text) {
    std::vector<int> out;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ',')) {
        if (part.empty()) continue;
        size_t dash = part.find('-');
        try {
            if (dash == std::string::npos) {
                out.push_back(std::stoi(part));
            } else {
                int a = std::stoi(part.substr(0, dash)), b = std::stoi(part.substr(dash + 1));
                for (int k = a; k <= b && out.size() < 1000000; ++k) out.push_back(k);
            }
        } catch (...) {
            throw InputError("--preview-layers",
                             "expected a list like 0,5,10-20, got " + quote(text));
        }
    }
    return out;
}

Json report_json(const slicer::SliceResult& r) {
    Json j;
    j["layers"] = r.figures.layers;
    j["filament_mm"] = r.figures.filament_mm;
    j["print_time_s"] = r.figures.print_time_s;
    j["travel_mm"] = r.figures.travel_mm;
    j["support_points"] = r.figures.support_points;
    j["routed_travels"] = r.figures.routed_travels;
    j["seconds"] = r.figures.seconds;
    j["warnings"] = r.warnings;
    return j;
}

// A model that slices to no extrusion at all (open, thinner than a bead, shrunk away by
// xy_size_compensation) is the user's to fix, not a G-code to print (issue 19, row 14).
void check_something_printed(const slicer::SliceResult& r, const std::string& file) {
    double total = 0;
    for (double mm : r.figures.filament_mm) total += mm;
    if (!(total > 0))
        throw InputError(file,
                         "nothing to print: no layer has any extrusion (is the mesh closed, "
                         "thicker than a bead, not shrunk away by xy_size_compensation?)");
}

}  // namespace

// `fabsynth slice --compare-gcode OURS.gcode THEIRS.gcode`: the figures of the PrusaSlicer
// comparison (bench/compare_prusaslicer.sh) as one JSON line.
int compare_gcode(const std::string& a, const std::string& b) {
    slicer::GcodeInfo ga = slicer::summarize_gcode(slicer::read_gcode_file(a)),
                      gb = slicer::summarize_gcode(slicer::read_gcode_file(b));
    auto ious = slicer::compare_external_regions(ga, gb, 0.1);
    // The rule of the comparison: every layer has IoU >= 0.90, except that a layer whose regions
    // cover less than 1 mm^2 (100 pixels at 0.1 mm) may instead have boundaries that are on
    // average less than half a pixel (0.05 mm) apart: on a 0.3 mm^2 sliver a 0.015 mm shift
    // already costs 0.1 of IoU, which measures the rasterisation, not the slicers.
    double sum = 0, mn = 1, mn_big = 1, worst_small_dev = 0;
    int below = 0, excused = 0;
    for (const auto& l : ious) {
        sum += l.iou, mn = std::min(mn, l.iou);
        if (l.union_mm2 >= 1.0) mn_big = std::min(mn_big, l.iou);  // 100 pixels or more
        if (l.iou >= 0.90) continue;
        ++below;
        if (l.union_mm2 < 1.0 && l.deviation_mm <= 0.05) {
            ++excused;
            worst_small_dev = std::max(worst_small_dev, l.deviation_mm);
        }
    }
    auto total = [](const std::vector<double>& v) {
        double t = 0;
        for (double x : v) t += x;
        return t;
    };
    Json j;
    j["layers"] = {ga.layers.size(), gb.layers.size()};
    j["iou_mean"] = ious.empty() ? 0.0 : sum / double(ious.size());
    j["iou_min"] = ious.empty() ? 0.0 : mn;
    j["iou_min_1mm2"] = ious.empty() ? 0.0 : mn_big;
    j["layers_below_0.90"] = below;
    j["small_layers_within_half_pixel"] = excused;  // of those, < 1 mm^2 and deviation <= 0.05
    j["small_layers_max_deviation_mm"] = worst_small_dev;
    j["rule_pass"] = !ious.empty() && below == excused;
    j["filament_mm"] = {total(ga.filament_mm), total(gb.filament_mm)};
    j["z_increasing"] = {ga.z_increasing, gb.z_increasing};
    j["xy_min"] = {ga.xy.min.x, ga.xy.min.y};
    j["xy_max"] = {ga.xy.max.x, ga.xy.max.y};
    Json per = Json::array();
    for (const auto& l : ious) per.push_back({l.z, l.iou, l.union_mm2, l.deviation_mm});
    j["per_layer"] = per;
    std::printf("%s\n", j.dump().c_str());
    return 0;
}

int run_slice(const Args& args) {
    if (args.size() == 3 && args[0] == "--compare-gcode") return compare_gcode(args[1], args[2]);
    for (const std::string& x : args)
        if (x == "--analyze") return run_slice_analyze(args);
    SliceArgs a = parse_slice_args(args, "slice");
    if (a.help) {
        std::printf(
            "usage: fabsynth slice MESH[:EXTRUDER]... -o OUT.gcode [options]\n\n"
            "Slices meshes (STL/OBJ/3MF/AMF) into G-code for an FFF printer with one or more\n"
            "extruders. MESH:2 prints that mesh with extruder 2 (1-based, like PrusaSlicer); a\n"
            "3MF/AMF with per-volume extruders assigns them itself.\n\n"
            "options:\n"
            "  -o, --output FILE        G-code to write (required)\n"
            "  --config FILE, --load FILE  settings from a PrusaSlicer .ini or a JSON object\n"
            "  --set KEY=VALUE          one setting (repeatable); --key-name VALUE works too\n"
            "  --report FILE.json       figures: layers, filament_mm, print_time_s, travel_mm,\n"
            "                           support_points, seconds per stage\n"
            "  --preview DIR            one PNG per layer (paths by type and extruder)\n"
            "  --preview-layers LIST    only these layers, e.g. 0,5,10-20\n"
            "  --no-center              keep the model's XY position (still dropped to z=0)\n"
            "  --date TEXT              header date (\"2024-01-01 at 00:00:00 UTC\"), for "
            "repeatable bytes\n"
            "  --clean-color            Clean Color (two colours without ooze, thesis ch. 1):\n"
            "                           clean_color=1, its stages are the settings from\n"
            "                           clean_color on below\n"
            "  --analyze FILE.gcode     ooze metrics of any G-code (ours, PrusaSlicer, "
            "CuraEngine):\n"
            "                           --set extruder_offset=0x0,33x0 [--report R.json]\n");
        print_settings_help();
        return 0;
    }
    if (a.meshes.empty()) throw InputError("", "slice: no mesh given (see fabsynth slice --help)");
    if (a.output.empty()) throw InputError("", "slice: -o OUT.gcode is required");
    // Every output checked (and every option parsed) before the slicing starts.
    Outputs outputs(slice_inputs(a));
    const std::string gcode_path = outputs.file(a.output);
    const std::string report_path = a.report.empty() ? "" : outputs.file(a.report);
    const std::string preview_dir = a.preview_dir.empty() ? "" : outputs.dir(a.preview_dir);
    const std::vector<int> preview_layers = parse_layer_list(a.preview_layers);
    check_print_settings(a.settings.settings);
    warn_settings(a.settings);
    slicer::SliceOptions o;
    o.center = a.center;
    o.date_time = a.date;
    o.generator = std::string("fabsynth ") + FABSYNTH_VERSION;
    Model model = load_slice_model(a, o.source_name);
    if (o.source_name.empty()) o.source_name = "model";
    std::string file_for_errors = a.meshes.size() == 1 ? a.meshes[0].first : "";
    slicer::SliceOptions oo = o;
    oo.source_name = file_for_errors.empty() ? o.source_name : file_for_errors;
    // One bar per long stage, made on the calling thread when the stage starts.
    std::unique_ptr<Progress> bar;
    oo.progress = [&bar](const std::string& stage, double fraction) {
        if (stage != "planner") return;  // the others take seconds
        if (fraction == 0) bar = std::make_unique<Progress>("clean color", 1000);
        if (bar) bar->set(long(fraction * 1000));
    };
    slicer::SliceResult r = naming_input(
        a.meshes[0].first, [&] { return slicer::slice(model, a.settings.settings, oo); });
    bar.reset();
    check_something_printed(r, a.meshes[0].first);
    for (const std::string& w : r.warnings)
        std::fprintf(stderr, "fabsynth: warning: %s\n", w.c_str());
    write_file_atomic(gcode_path, r.gcode);
    if (!preview_dir.empty()) {
        if (r.clean_color)
            cleancolor::write_clean_color_previews(r.layers, preview_dir, preview_layers);
        else
            slicer::write_previews(r.layers, preview_dir, preview_layers);
    }
    if (!report_path.empty()) {
        Json j = report_json(r);
        if (r.clean_color) j.update(clean_color_report(r.clean_figures));
        write_json_file(report_path, j);
    }
    outputs.commit();
    return 0;
}

}  // namespace fab::cli
