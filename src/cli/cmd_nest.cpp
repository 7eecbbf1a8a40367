// `fabsynth nest INSTANCE.json -o OUT.json [--svg OUT.svg] [--seconds S]`: strip packing with the
// furniture docking engine; the result is validated exactly before it is written.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "cli/parse_args.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/progress.h"
#include "furniture/nest.h"

namespace fab::cli {

int run_nest(const Args& args) {
    CLI::App app{"Strip packing of polygons (the furniture docking engine, thesis 2.2.3.2)", "fabsynth nest"};
    std::string input, output, svg, report, check;
    furniture::NestParams params;
    app.add_option("instance", input, "strip-packing instance (JSON: strip_height, items)")->required();
    app.add_option("-o,--output", output, "result JSON {length, density, placements}")->required();
    app.add_option("--svg", svg, "picture of the packing");
    app.add_option("--seconds", params.seconds, "time budget in seconds")->capture_default_str();
    app.add_option("--dockings", params.max_dockings, "budget in dockings per search (repeatable; overrides --seconds)");
    app.add_option("--rows", params.rows, "raster rows across the strip (0: chosen per instance)")->capture_default_str();
    app.add_option("--pixel", params.pixel, "raster scale in instance units (overrides --rows; 0: chosen per instance)");
    app.add_option("--chains", params.chains, "independent searches run in parallel")->capture_default_str();
    app.add_option("--seed", params.seed, "random seed")->capture_default_str();
    app.add_option("--criterion", params.criterion, "docking ties: 0 E then right edge, 1 right edge first, 2 E of the right height-field")
        ->capture_default_str();
    app.add_option("--settle", params.settle, "left/down moves after each drop")->capture_default_str();
    app.add_option("--temperature", params.temperature, "annealing temperature (relative length; 0: descent only)")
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
    app.add_option("--moves", params.max_moves,
                   "budget of the overlap search in moved parts per search (repeatable with --dockings)");
    app.add_option("--raster-share", params.raster_share,
                   "share of the time for the raster docking that starts the overlap search")
        ->capture_default_str();
    app.add_option("--overlap-search", params.overlap_search,
                   "overlap minimisation on exact polygons after the docking (1) or docking only (0)")
        ->capture_default_str();
    app.add_option("--report", report, "figures: length, density, dockings, seconds");
    if (!parse_args(app, args, "nest")) return 0;
    if (!(params.seconds > 0) && params.max_dockings < 0) throw InputError("", "--seconds must be positive");
    if (params.chains < 1 || params.chains > 64) throw InputError("", "--chains must be in 1..64");
    if (params.rows < 0 || params.rows > 4000) throw InputError("", "--rows must be in 0..4000");
    if (!(params.spacing >= 0 && params.spacing < 1e9)) throw InputError("", "--spacing must be >= 0");
    if (!(params.raster_share > 0 && params.raster_share <= 1))
        throw InputError("", "--raster-share must be in (0, 1]");
    furniture::NestInstance inst = furniture::read_nest_instance(input);
    furniture::NestResult r;
    {
        Progress bar("nest " + (inst.name.empty() ? input : inst.name), 1000);
        r = furniture::nest(inst, params, [&](double t, double d) {
            char note[64];
            std::snprintf(note, sizeof note, "best density %.2f %%", 100 * d);
            bar.set_note(note);
            bar.set(params.max_dockings < 0 ? long(1000 * std::min(1.0, t / params.seconds)) : 0);
        });
    }
    furniture::NestCheck c = furniture::validate_nest(inst, r, 1e-6, params.spacing);
    if (!c.ok()) {
        std::fprintf(stderr, "fabsynth: internal error: packing failed validation (%d overlaps, largest %g; %d outside)\n",
                     c.overlapping_pairs, c.max_overlap_area, c.outside);
        return 1;
    }
    write_json_file(output, furniture::nest_to_json(r));
    if (!svg.empty()) write_file_atomic(svg, furniture::nest_svg(inst, r));
    if (!report.empty()) {
        Json j{{"instance", inst.name},       {"length", r.length},   {"density", r.density},
               {"pixel", r.pixel},            {"dockings", r.dockings}, {"seconds", r.seconds},
               {"placements", r.placements.size()}, {"validated", true}};
        write_json_file(report, j);
    }
    std::printf("%s: length %.6g, density %.2f %% (%zu copies, %ld dockings, %.1f s)\n",
                inst.name.c_str(), r.length, 100 * r.density, r.placements.size(), r.dockings, r.seconds);
    return 0;
}

}  // namespace fab::cli
