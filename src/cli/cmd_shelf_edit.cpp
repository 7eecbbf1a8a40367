// `fabsynth shelf-edit SHELF.json --move PLANK.AXIS=DELTA [--move ...] -o NEW.json`: moves planks
// of a synthesised shelf keeping its topology (thesis 3.2.2, Algorithm 9).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "cli/parse_args.h"
#include "core/atomic_file.h"
#include "core/bitmap.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/outputs.h"
#include "shelf/edit.h"
#include "shelf/shelf_json.h"
#include "shelf/views.h"

namespace fab::cli {
namespace {

const char* kAbout =
    "Moves plank variables of a shelf written by `fabsynth shelf` (AXIS: x, y, z or length; DELTA "
    "in "
    "mm). The other planks follow by the least-norm change that keeps every connection; the move "
    "stops or slides where a plank would enter an item or an avoid zone, stop holding its item, or "
    "make the shelf tip over.";

}  // namespace

int run_shelf_edit(const Args& args) {
    CLI::App app{kAbout, "fabsynth shelf-edit"};
    std::string in, out, png, report_path;
    std::vector<std::string> move_specs;
    app.add_option("shelf", in, "a shelf.json written by `fabsynth shelf`")->required();
    app.add_option("--move", move_specs, "PLANK.AXIS=DELTA, e.g. p3.z=40 (repeat for more)")
        ->required()
        ->allow_extra_args(false);
    app.add_option("-o,--output", out, "the edited shelf.json")->required();
    app.add_option("--png", png, "also draw the edited shelf's views");
    app.add_option("--report", report_path,
                   "write the figures (reached, feasible, solves) as JSON");
    if (!parse_args(app, args, "shelf-edit")) return 0;
    std::vector<shelf::Move> moves;
    for (const std::string& m : move_specs) moves.push_back(shelf::parse_move(m));
    Outputs outputs({in});
    const std::string out_file = outputs.file(out);
    const std::string png_file = png.empty() ? "" : outputs.file(png);
    const std::string report_file = report_path.empty() ? "" : outputs.file(report_path);
    shelf::Shelf s = shelf::read_shelf(in);
    shelf::EditResult r;
    try {
        r = shelf::edit_shelf(s, moves);
    } catch (const InputError& e) {
        throw InputError(in, e.what());
    }
    write_file_atomic(out_file, shelf::shelf_to_json(r.shelf).dump(1) + "\n");
    if (!png_file.empty()) write_png(png_file, shelf::render_views(r.shelf));
    Json report = {{"reached", r.reached},
                   {"feasible", r.feasible},
                   {"dynamic_constraints", r.dynamic_constraints},
                   {"solves", r.solves},
                   {"seconds", {{"edit", r.seconds}}}};
    if (!report_file.empty()) write_json_file(report_file, report);
    outputs.commit();
    std::printf("shelf-edit: %s, %s, %d dynamic constraints, %.2f ms -> %s\n",
                r.reached ? "moved in full" : "stopped where the shelf would break",
                r.feasible ? "feasible" : "NOT feasible", r.dynamic_constraints, r.seconds * 1e3,
                out.c_str());
    return 0;
}

}  // namespace fab::cli
