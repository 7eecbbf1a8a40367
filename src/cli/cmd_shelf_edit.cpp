// `fabsynth shelf-edit SHELF.json --move PLANK.AXIS=DELTA [--move-item ITEM.AXIS=DELTA]
// [--resize-item ITEM.AXIS=DELTA] -o NEW.json [--cutlist-csv F] [--cutlist-svg F]`: edits a
// synthesised shelf keeping its topology (thesis 3.2.2, Algorithm 9).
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
#include "shelf/cutlist.h"
#include "shelf/edit.h"
#include "shelf/export.h"
#include "shelf/item_edit.h"
#include "shelf/sag.h"
#include "shelf/shelf_json.h"
#include "shelf/views.h"

namespace fab::cli {
namespace {

const char* kAbout =
    "Edits a shelf written by `fabsynth shelf`: moves plank variables (AXIS x, y, z or length), "
    "moves items (the plank holding one carries it) or resizes them (the max face moves; the "
    "holding plank grows under it), DELTA in mm. The other planks follow by the least-norm change "
    "that keeps every connection; an edit stops or slides where a plank would enter an item or an "
    "avoid zone, stop holding its item, or make the shelf tip over. Plank moves apply first, then "
    "item moves and resizes in the order given. --cutlist-csv/--cutlist-svg write the cut list of "
    "the edited shelf, as `fabsynth shelf` does.";

struct EditOptions {
    std::vector<std::string> moves, item_moves, item_sizes;
};

// Plank moves at once (one Algorithm 9 run), then each item edit on the result.
shelf::EditResult apply_edits(const shelf::Shelf& s, const EditOptions& o) {
    shelf::EditResult total;
    total.shelf = s;
    total.reached = true;
    auto add = [&](const shelf::EditResult& r) {
        total.shelf = r.shelf;
        total.reached = total.reached && r.reached;
        total.dynamic_constraints += r.dynamic_constraints;
        total.solves += r.solves;
        total.seconds += r.seconds;
    };
    std::vector<shelf::Move> moves;
    for (const std::string& m : o.moves) moves.push_back(shelf::parse_move(m));
    if (!moves.empty()) add(shelf::edit_shelf(total.shelf, moves));
    for (const auto* list : {&o.item_moves, &o.item_sizes}) {
        const bool resize = list == &o.item_sizes;
        for (const std::string& m : *list)
            add(shelf::edit_item(total.shelf,
                                 shelf::parse_item_edit(m, total.shelf, resize,
                                                        resize ? "--resize-item" : "--move-item")));
    }
    // The edit is over: spans it made too long get props, as every shelf `fabsynth shelf` hands
    // out.
    total.sag_pillars = shelf::prop_sagging_spans(total.shelf);
    total.sag = shelf::check_sag(total.shelf, total.shelf.material);
    total.feasible = shelf::assess(total.shelf).feasible;
    return total;
}

}  // namespace

int run_shelf_edit(const Args& args) {
    CLI::App app{kAbout, "fabsynth shelf-edit"};
    std::string in, out, png, report_path, csv, svg;
    EditOptions o;
    app.add_option("shelf", in, "a shelf.json written by `fabsynth shelf`")->required();
    app.add_option("--move", o.moves, "PLANK.AXIS=DELTA, e.g. p3.z=40 (repeat for more)")
        ->allow_extra_args(false);
    app.add_option("--move-item", o.item_moves, "ITEM.AXIS=DELTA, ITEM a name or #N (from 0)")
        ->allow_extra_args(false);
    app.add_option("--resize-item", o.item_sizes, "ITEM.AXIS=DELTA: the item's max face moves")
        ->allow_extra_args(false);
    app.add_option("-o,--output", out, "the edited shelf.json")->required();
    app.add_option("--png", png, "also draw the edited shelf's views");
    app.add_option("--cutlist-csv", csv, "also write the edited shelf's cut list (CSV)");
    app.add_option("--cutlist-svg", svg, "also draw the edited shelf's cut list (SVG)");
    app.add_option("--report", report_path,
                   "write the figures (reached, feasible, solves, stock planks...) as JSON");
    if (!parse_args(app, args, "shelf-edit")) return 0;
    if (o.moves.empty() && o.item_moves.empty() && o.item_sizes.empty())
        throw InputError("--move", "give at least one --move, --move-item or --resize-item");
    for (const std::string& m : o.moves) shelf::parse_move(m);  // malformed: before any reading
    Outputs outputs({in});
    auto file = [&](const std::string& f) { return f.empty() ? f : outputs.file(f); };
    const std::string out_file = file(out), png_file = file(png), report_file = file(report_path),
                      csv_file = file(csv), svg_file = file(svg);
    shelf::Shelf s = shelf::read_shelf(in);
    shelf::EditResult r;
    try {
        r = apply_edits(s, o);
    } catch (const InputError& e) {
        throw InputError(in, e.what());
    }
    shelf::CutList cuts = naming_input(in, [&] { return shelf::shelf_cut_list(r.shelf); });
    write_file_atomic(out_file, shelf::shelf_to_json(r.shelf).dump(1) + "\n");
    if (!png_file.empty()) write_png(png_file, shelf::render_views(r.shelf));
    if (!csv_file.empty()) write_file_atomic(csv_file, shelf::cutlist_csv(cuts));
    if (!svg_file.empty()) write_file_atomic(svg_file, shelf::cutlist_svg(cuts));
    Json report = shelf::shelf_figures(r.shelf, cuts);
    report.update({{"reached", r.reached},
                   {"feasible", r.feasible},
                   {"dynamic_constraints", r.dynamic_constraints},
                   {"solves", r.solves},
                   {"sag", shelf::sag_json(r.sag)},
                   {"sag_pillars", r.sag_pillars},
                   {"seconds", {{"edit", r.seconds}}}});
    if (!report_file.empty()) write_json_file(report_file, report);
    outputs.commit();
    std::printf("shelf-edit: %s, %s, %d dynamic constraints, %zu stock planks, %.2f ms -> %s\n",
                r.reached ? "moved in full" : "stopped where the shelf would break",
                r.feasible ? "feasible" : "NOT feasible", r.dynamic_constraints, cuts.bars.size(),
                r.seconds * 1e3, out.c_str());
    return 0;
}

}  // namespace fab::cli
