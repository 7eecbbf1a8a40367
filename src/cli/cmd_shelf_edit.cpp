// `fabsynth shelf-edit SHELF.json --move PLANK.AXIS=DELTA [--move ...] -o NEW.json`: moves planks
// of a synthesised shelf keeping its topology (thesis 3.2.2, Algorithm 9).
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/bitmap.h"
#include "core/error.h"
#include "core/json_io.h"
#include "shelf/edit.h"
#include "shelf/shelf_json.h"
#include "shelf/views.h"

namespace fab::cli {
namespace {

const char* kUsage =
    "usage: fabsynth shelf-edit SHELF.json --move PLANK.AXIS=DELTA [--move ...] -o NEW.json\n"
    "          [--png VIEWS.png] [--report FILE.json]\n"
    "Moves plank variables of a shelf written by `fabsynth shelf` (AXIS: x, y, z or length; DELTA "
    "in\n"
    "mm). The other planks follow by the least-norm change that keeps every connection; the move\n"
    "stops or slides where a plank would enter an item or an avoid zone, stop holding its item,\n"
    "or make the shelf tip over.\n";

}  // namespace

int run_shelf_edit(const Args& args) {
    std::string in, out, png, report_path;
    std::vector<shelf::Move> moves;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) throw InputError("", a + " needs a value");
            return args[++i];
        };
        if (a == "--help" || a == "-h") {
            std::printf("%s", kUsage);
            return 0;
        } else if (a == "-o" || a == "--output") {
            out = value();
        } else if (a == "--move") {
            moves.push_back(shelf::parse_move(value()));
        } else if (a == "--png") {
            png = value();
        } else if (a == "--report") {
            report_path = value();
        } else if (!a.empty() && a[0] == '-') {
            throw InputError("", "unknown option '" + a + "' (see fabsynth shelf-edit --help)");
        } else if (in.empty()) {
            in = a;
        } else {
            throw InputError("", "more than one SHELF.json given");
        }
    }
    if (in.empty() || out.empty() || moves.empty()) {
        std::fprintf(stderr, "%s", kUsage);
        return 2;
    }
    shelf::Shelf s = shelf::read_shelf(in);
    shelf::EditResult r;
    try {
        r = shelf::edit_shelf(s, moves);
    } catch (const InputError& e) {
        throw InputError(in, e.what());
    }
    write_file_atomic(out, shelf::shelf_to_json(r.shelf).dump(1) + "\n");
    if (!png.empty()) write_png(png, shelf::render_views(r.shelf));
    Json report = {{"reached", r.reached},
                   {"feasible", r.feasible},
                   {"dynamic_constraints", r.dynamic_constraints},
                   {"solves", r.solves},
                   {"seconds", {{"edit", r.seconds}}}};
    if (!report_path.empty()) write_json_file(report_path, report);
    std::printf("shelf-edit: %s, %s, %d dynamic constraints, %.2f ms -> %s\n",
                r.reached ? "moved in full" : "stopped where the shelf would break",
                r.feasible ? "feasible" : "NOT feasible", r.dynamic_constraints, r.seconds * 1e3,
                out.c_str());
    return 0;
}

}  // namespace fab::cli
