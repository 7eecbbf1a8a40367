// `fabsynth nest INSTANCE.json -o OUT.json [--svg OUT.svg] [--seconds S]`: strip packing with the
// furniture docking engine; the result is validated exactly before it is written.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "cli/commands.h"
#include "cli/nest_sheets.h"
#include "cli/parse_args.h"
#include "core/atomic_file.h"
#include "core/checked.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/memory_budget.h"
#include "core/outputs.h"
#include "core/progress.h"
#include "furniture/nest.h"

namespace fab::cli {

namespace {

void check_nest_options(const furniture::NestParams& p) {
    if (p.max_dockings < 0) checked(p.seconds, {0, 1e6, true}, "--seconds");
    checked_int(p.chains, 1, 64, "--chains");
    checked_int(p.rows, 0, 4000, "--rows");
    checked(p.pixel, {0, 1e9}, "--pixel");
    checked_int(p.criterion, 0, 2, "--criterion");
    checked_int(p.settle, 0, 1000, "--settle");
    checked_int(p.settle_chosen, 0, 1000, "--settle-chosen");
    checked(p.temperature, {0, 100}, "--temperature");
    checked_int(p.reach, 0, 1000000, "--reach");
    checked(p.spacing, {0, 1e9}, "--spacing");
    checked(p.raster_share, {0, 1, true}, "--raster-share");
}

// An upper bound of the rasters before they are made: each copy keeps its orientations' rasters
// (at most its diagonal squared in pixels), the strip is as long as all copies side by side.
void check_nest_memory(const furniture::NestInstance& inst, const furniture::NestParams& p,
                       const std::string& file) {
    const double rows = p.pixel > 0 ? inst.strip_height / p.pixel : p.rows > 0 ? p.rows : 260;
    const double pixel = inst.strip_height / rows;
    double bytes = 0, strip = 0;
    for (const furniture::NestItem& it : inst.items) {
        const Vec2 s = bounds(it.shape).size();
        const double d = std::hypot(s.x, s.y) / pixel + 2;
        bytes += double(it.demand) * double(it.orientations.size()) * d * d * 8;
        strip += double(it.demand) * d;
    }
    bytes += strip * rows * 8 * p.chains;
    check_memory(bytes, "the rasters of " + std::to_string(inst.items.size()) + " items", file,
                 "use fewer copies or a coarser --rows/--pixel");
}

// The options of sheet nesting (drawings on sheets).
void add_sheet_options(CLI::App& app, SheetOptions& sheet) {
    app.add_option(
        "--sheet", sheet.sheets,
        "sheet size WxH in mm, optionally :COUNT (repeatable; the last one as often as needed)");
    app.add_option("--margin", sheet.params.margin,
                   "least distance from a part to the sheet's edge (mm)")
        ->capture_default_str();
    app.add_option("--kerf", sheet.kerf,
                   "beam width (mm): added to the spacing, cut paths offset by half of it")
        ->capture_default_str();
    app.add_option("--copies", sheet.copies, "copies of every part of the drawings")
        ->capture_default_str();
    app.add_option("--rotations", sheet.rotations, "allowed rotations in degrees, comma-separated")
        ->capture_default_str();
    app.add_option("--part-in-part", sheet.params.part_in_part,
                   "small parts inside the holes of big ones (1) or not (0)")
        ->capture_default_str();
    app.add_option("--strip-engine", sheet.params.strip_engine,
                   "repack the last sheets with the exact strip engine (1) or not (0)")
        ->capture_default_str();
    app.add_option("--orders", sheet.params.max_orders,
                   "orders tried per search (repeatable; overrides --seconds)");
    app.add_option("--hull-above", sheet.params.hull_above,
                   "outlines with more vertices are placed by their convex hull (0: never)")
        ->capture_default_str();
    app.add_option("--simplify", sheet.params.simplify,
                   "placement outlines may be this much larger (mm)")
        ->capture_default_str();
}

// The options of the strip-packing engine (also the searches of sheet nesting).
void add_engine_options(CLI::App& app, furniture::NestParams& params) {
    app.add_option("--seconds", params.seconds, "time budget in seconds")->capture_default_str();
    app.add_option("--dockings", params.max_dockings,
                   "budget in dockings per search (repeatable; overrides --seconds)");
    app.add_option("--rows", params.rows, "raster rows across the strip (0: chosen per instance)")
        ->capture_default_str();
    app.add_option("--pixel", params.pixel,
                   "raster scale in instance units (overrides --rows; 0: chosen per instance)");
    app.add_option("--chains", params.chains, "independent searches run in parallel")
        ->capture_default_str();
    app.add_option("--seed", params.seed, "random seed")->capture_default_str();
    app.add_option(
           "--criterion", params.criterion,
           "docking ties: 0 E then right edge, 1 right edge first, 2 E of the right height-field")
        ->capture_default_str();
    app.add_option("--settle", params.settle, "left/down moves after each drop")
        ->capture_default_str();
    app.add_option("--temperature", params.temperature,
                   "annealing temperature (relative length; 0: descent only)")
        ->capture_default_str();
    app.add_option("--shuffle-odd-chains", params.shuffle_odd_chains,
                   "odd chains start from a random order (1) or all from decreasing area (0)")
        ->capture_default_str();
    app.add_option("--reach", params.reach,
                   "moves shift a part at most this many places in the order (0: anywhere)")
        ->capture_default_str();
    app.add_option("--settle-chosen", params.settle_chosen,
                   "left/down moves of the chosen drop only")
        ->capture_default_str();
    app.add_option("--exact", params.exact,
                   "finally slide the exact polygons left/down (1) or not (0)")
        ->capture_default_str();
    app.add_option("--spacing", params.spacing, "least distance between parts (instance units)")
        ->capture_default_str();
    app.add_option(
        "--moves", params.max_moves,
        "budget of the overlap search in moved parts per search (repeatable with --dockings)");
    app.add_option("--raster-share", params.raster_share,
                   "share of the time for the raster docking that starts the overlap search")
        ->capture_default_str();
    app.add_option(
           "--overlap-search", params.overlap_search,
           "overlap minimisation on exact polygons after the docking (1) or docking only (0)")
        ->capture_default_str();
    app.add_option("--share-best", params.share_best,
                   "the chains compress the shortest layout their explorations found (1) or each "
                   "its own (0)")
        ->capture_default_str();
}

// A strip-packing instance nested, validated exactly, then written.
int nest_strip(const std::string& input, const std::string& output, const std::string& svg,
               const std::string& report, const furniture::NestParams& params) {
    Outputs outputs({input});
    const std::string out_path = outputs.file(output);
    const std::string svg_path = svg.empty() ? "" : outputs.file(svg);
    const std::string report_path = report.empty() ? "" : outputs.file(report);
    furniture::NestInstance inst = furniture::read_nest_instance(input);
    check_nest_memory(inst, params, input);
    furniture::NestResult r;
    naming_input(input, [&] {
        Progress bar("nest " + (inst.name.empty() ? input : inst.name), 1000);
        r = furniture::nest(inst, params, [&](double t, double d) {
            char note[64];
            std::snprintf(note, sizeof note, "best density %.2f %%", 100 * d);
            bar.set_note(note);
            bar.set(params.max_dockings < 0 ? long(1000 * std::min(1.0, t / params.seconds)) : 0);
        });
    });
    furniture::NestCheck c = furniture::validate_nest(inst, r, 1e-6, params.spacing);
    if (!c.ok()) {
        std::fprintf(stderr,
                     "fabsynth: internal error: packing failed validation (%d overlaps, largest "
                     "%g; %d outside)\n",
                     c.overlapping_pairs, c.max_overlap_area, c.outside);
        return 1;
    }
    write_json_file(out_path, furniture::nest_to_json(r));
    if (!svg_path.empty()) write_file_atomic(svg_path, furniture::nest_svg(inst, r));
    if (!report_path.empty()) {
        Json j{{"instance", inst.name},
               {"length", r.length},
               {"density", r.density},
               {"pixel", r.pixel},
               {"dockings", r.dockings},
               {"seconds", r.seconds},
               {"placements", r.placements.size()},
               {"validated", true}};
        write_json_file(report_path, j);
    }
    outputs.commit();
    std::printf("%s: length %.6g, density %.2f %% (%zu copies, %ld dockings, %.1f s)\n",
                inst.name.c_str(), r.length, 100 * r.density, r.placements.size(), r.dockings,
                r.seconds);
    return 0;
}

}  // namespace

int run_nest(const Args& args) {
    CLI::App app{
        "Nesting: parts from DXF/SVG drawings on sheets, or strip packing of a JSON instance",
        "fabsynth nest"};
    std::vector<std::string> inputs;
    std::string output, svg, report;
    furniture::NestParams params;
    SheetOptions sheet;
    app.add_option(
           "inputs", inputs,
           "drawings (.dxf, .svg), a job (.json with 'parts' and 'sheets') or a strip-packing "
           "instance (.json with 'strip_height')")
        ->required();
    app.add_option("-o,--output", output,
                   "strip packing: result JSON; drawings: output stem (STEM.json, STEM_1.dxf, "
                   "STEM_1.svg, ...)")
        ->required();
    add_sheet_options(app, sheet);
    app.add_option("--svg", svg, "picture of the packing");
    add_engine_options(app, params);
    app.add_option("--report", report, "figures: length, density, dockings, seconds");
    if (!parse_args(app, args, "nest")) return 0;
    check_nest_options(params);
    if (is_sheet_job(inputs)) return run_sheet_nest(inputs, output, params, sheet);
    return nest_strip(inputs[0], output, svg, report, params);
}

}  // namespace fab::cli
