// fabsynth-jobs: shelf
// The Shelf tab: `shelf` synthesises from a spec (items, avoid zones, plank, stock, room);
// `shelf-edit` moves planks and items of a synthesised shelf.json keeping topology and
// feasibility, and cuts the edited shelf's stock again.
// Both run the command line's code, so shelf.json, shelf.obj, cutlist.* match `fabsynth shelf`.
#include "core/error.h"
#include "server/pipeline.h"

namespace fab::server {

namespace {

Json run_shelf_job(JobContext& ctx) {
    std::string spec = ctx.first_input(".json");
    if (spec.empty()) {
        if (!ctx.params.contains("spec") || !ctx.params["spec"].is_object())
            throw InputError("params", "give 'spec' (an object) or upload a spec .json");
        spec = ctx.write_input_json("spec.json", ctx.params["spec"]);
    }
    std::vector<std::string> args = {"shelf", spec, "-o", ctx.output_dir.string()};
    if (ctx.params.contains("variations")) {
        const Json& v = ctx.params["variations"];
        if (!v.is_number_integer() || v.get<int>() < 0 || v.get<int>() > 50)
            throw InputError("params", "'variations' must be an integer in [0, 50]");
        args.insert(args.end(), {"--variations", std::to_string(v.get<int>())});
    }
    ctx.run(args);
    return ctx.read_output_json("report.json");
}

// Appends `--OPTION entry` for each string of params[key] (absent: none).
void add_edits(const JobContext& ctx, const char* key, const char* option,
               std::vector<std::string>& args) {
    if (!ctx.params.contains(key)) return;
    const Json& list = ctx.params[key];
    if (!list.is_array() || list.size() > 100)
        throw InputError("params", std::string("'") + key + "' must be an array of strings");
    for (const Json& m : list) {
        if (!m.is_string())
            throw InputError("params", std::string("'") + key + "' entries must be strings");
        args.insert(args.end(), {option, m.get<std::string>()});
    }
}

// params: {"shelf": <shelf.json object>, "moves": ["PLANK.AXIS=DELTA", ...], "item_moves":
// ["ITEM.AXIS=DELTA", ...], "item_sizes": [...]}: at least one edit.
Json run_shelf_edit_job(JobContext& ctx) {
    std::string shelf = ctx.first_input(".json");
    if (shelf.empty()) {
        if (!ctx.params.contains("shelf") || !ctx.params["shelf"].is_object())
            throw InputError("params", "give 'shelf' (a shelf.json object) or upload one");
        shelf = ctx.write_input_json("shelf.json", ctx.params["shelf"]);
    }
    std::string out = ctx.output_dir.string();
    std::vector<std::string> args = {"shelf-edit",
                                     shelf,
                                     "-o",
                                     out + "/shelf.json",
                                     "--png",
                                     out + "/views.png",
                                     "--cutlist-csv",
                                     out + "/cutlist.csv",
                                     "--cutlist-svg",
                                     out + "/cutlist.svg",
                                     "--report",
                                     out + "/report.json"};
    const size_t fixed = args.size();
    add_edits(ctx, "moves", "--move", args);
    add_edits(ctx, "item_moves", "--move-item", args);
    add_edits(ctx, "item_sizes", "--resize-item", args);
    if (args.size() == fixed)
        throw InputError("params",
                         "give 'moves', 'item_moves' or 'item_sizes': a non-empty array of "
                         "\"NAME.AXIS=DELTA\" strings");
    ctx.run(args);
    return ctx.read_output_json("report.json");
}

}  // namespace

void register_jobs_shelf(Registry& r) {
    r.add({"shelf", "Shelf", run_shelf_job, Json::object(), {"shelf/books_three_levels.json"}});
    r.add({"shelf-edit", "Shelf edit", run_shelf_edit_job, Json::object(), {}});
}

}  // namespace fab::server
