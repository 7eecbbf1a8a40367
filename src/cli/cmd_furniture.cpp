// `fabsynth furniture DESIGN.json -o OUTDIR --board 1220x2440 [--board ...] --thickness 18`:
// MinWastage (thesis 2.2) on a parametric flat-pack design; per suggestion k: design_k.json,
// cut_k.svg, cut_k.dxf, model_k.obj, preview_k.png; report.json with usage before and after.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/parse_args.h"
#include "core/error.h"
#include "core/progress.h"
#include "furniture/furniture_output.h"
#include "furniture/min_wastage.h"

namespace fab::cli {

namespace {

furniture::BoardMm parse_board(const std::string& s) {
    auto x = s.find_first_of("xX");
    try {
        if (x != std::string::npos) {
            size_t used = 0;
            double w = std::stod(s.substr(0, x), &used);
            double h = std::stod(s.substr(x + 1));
            if (w > 0 && h > 0 && w < 1e5 && h < 1e5) return {w, h};
        }
    } catch (...) {
    }
    throw InputError("", "--board '" + s + "': expected WIDTHxHEIGHT in mm, e.g. 1220x2440");
}

}  // namespace

int run_furniture(const Args& args) {
    CLI::App app{"Waste-minimising flat-pack furniture design (thesis 2.2, MinWastage)", "fabsynth furniture"};
    std::string input, outdir, report, joints = "finger";
    std::vector<std::string> board_specs, defines;
    double thickness = 0, kerf = 0;
    furniture::MinWastageParams params;
    app.add_option("design", input, "parametric design (JSON)")->required();
    app.add_option("-o,--output", outdir, "output folder")->required();
    app.add_option("--board", board_specs, "master board WxH in mm (repeat for overflow boards)");
    app.add_option("--thickness", thickness, "board thickness in mm (default: the design's)");
    app.add_option("--resolution", params.exploration.pixel, "layout raster, mm per pixel")->capture_default_str();
    app.add_option("--suggestions", params.keep, "K, designs kept and written")->capture_default_str();
    app.add_option("--rounds", params.rounds, "G, rounds of MinWastage")->capture_default_str();
    app.add_option("--explorations", params.explorations, "exploration threads per kept design")->capture_default_str();
    app.add_option("--iterations", params.exploration.improve_iterations, "N of ImproveDesign")->capture_default_str();
    app.add_option("--seed", params.seed, "random seed")->capture_default_str();
    app.add_option("--kerf", kerf, "cut width in mm (cut paths offset by half of it)")->capture_default_str();
    app.add_option("--joints", joints,
                   "finger | dowel | auto (dowels from 20 mm) | none; interleaved planks get "
                   "cross-halvings unless none; parts are packed with their joints")
        ->capture_default_str();
    app.add_option("-D", defines, "override a parameter: -D name=value");
    app.add_option("--report", report, "figures (default OUTDIR/report.json)");
    if (!parse_args(app, args, "furniture")) return 0;
    if (!(params.exploration.pixel >= 0.05 && params.exploration.pixel <= 50))
        throw InputError("", "--resolution must be in [0.05, 50] mm per pixel");
    if (params.keep < 1 || params.keep > 64) throw InputError("", "--suggestions must be in 1..64");
    if (params.rounds < 0 || params.rounds > 20) throw InputError("", "--rounds must be in 0..20");
    if (params.explorations < 1 || params.explorations > 64) throw InputError("", "--explorations must be in 1..64");
    if (kerf < 0 || kerf > 10) throw InputError("", "--kerf must be in [0, 10] mm");
    furniture::JointKind jk = furniture::parse_joint_kind(joints);
    params.exploration.joints.kind = jk;  // packed as cut: the layout optimised is the one written
    params.exploration.kerf = kerf;
    furniture::Design design = furniture::read_design(input);
    if (thickness > 0) design.thickness = thickness;
    if (!(design.thickness > 0 && design.thickness < 500)) throw InputError(input, "thickness must be in (0, 500) mm");
    for (const std::string& d : defines) {
        auto eq = d.find('=');
        double v = 0;
        try {
            if (eq == std::string::npos) throw 0;
            v = std::stod(d.substr(eq + 1));
        } catch (...) {
            throw InputError("", "-D '" + d + "': expected name=value");
        }
        furniture::set_parameter(design, d.substr(0, eq), v);
    }
    std::vector<furniture::BoardMm> boards_mm;
    for (const std::string& s : board_specs) boards_mm.push_back(parse_board(s));
    if (boards_mm.empty())
        for (auto [w, h] : design.boards) boards_mm.push_back({w, h});
    if (boards_mm.empty()) boards_mm.push_back({1220, 2440});
    furniture::check_parts_fit(design, boards_mm, params.exploration.pixel);

    Stopwatch sw;
    furniture::MinWastageResult result;
    {
        Progress bar("furniture " + design.name, 1000);
        result = furniture::min_wastage(design, furniture::to_pixels(boards_mm, params.exploration.pixel), params,
                                        [&](long done, long planned, double usage) {
                                            char note[64];
                                            std::snprintf(note, sizeof note, "best usage %.3f", usage);
                                            bar.set_note(note);
                                            bar.set(long(1000.0 * done / std::max(1L, planned)));
                                        });
    }
    double seconds = sw.seconds();
    if (result.suggestions.empty() || !result.suggestions.front().layout.ok)
        throw InputError(input, "docking finds no layout of the parts on the given boards; add a --board or enlarge it");
    std::filesystem::create_directories(outdir);
    furniture::OutputOptions oo;
    oo.kerf = kerf;
    oo.joints = jk;
    oo.pixel = params.exploration.pixel;
    Json rep = furniture::write_suggestions(design, boards_mm, result, outdir, oo);
    rep["seconds"] = {{"min_wastage", seconds}, {"total", sw.seconds()}};
    rep["seed"] = params.seed;
    write_json_file(report.empty() ? outdir + "/report.json" : report, rep);
    const Json& before = rep["usage_before"];
    char identity[16] = "no fit";
    if (!before.is_null()) std::snprintf(identity, sizeof identity, "%.3f", before.get<double>());
    std::printf(
        "%s: usage %s (identity order) / %.3f (same effort) -> %.3f (%zu suggestions, %.1f s)\n",
        design.name.c_str(), identity, rep["usage_before_same_effort"].get<double>(),
        rep["usage_after"].get<double>(), result.suggestions.size(), seconds);
    return 0;
}

}  // namespace fab::cli
