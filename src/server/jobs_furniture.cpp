// fabsynth-jobs: furniture
// The Furniture tab: a parametric design (object or uploaded .json) and master boards through
// `fabsynth furniture` (kerf and thickness passed on): suggestions cut_k.svg/.dxf, model_k.obj,
// preview_k.png, report.json.
#include <tuple>

#include "core/error.h"
#include "server/pipeline.h"

namespace fab::server {

namespace {

std::string integer_arg(const Json& params, const char* key, int lo, int hi) {
    const Json& v = params[key];
    if (!v.is_number_integer() || v.get<int>() < lo || v.get<int>() > hi)
        throw InputError("params", std::string("'") + key + "' must be an integer in [" +
                                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return std::to_string(v.get<int>());
}

Json run_furniture_job(JobContext& ctx) {
    std::string design = ctx.first_input(".json");
    if (design.empty()) {
        if (!ctx.params.contains("design") || !ctx.params["design"].is_object())
            throw InputError("params", "give 'design' (an object) or upload a design .json");
        design = ctx.write_input_json("design.json", ctx.params["design"]);
    }
    std::string out = ctx.output_dir.string();
    std::vector<std::string> args = {"furniture", design,     "-o",
                                     out,         "--report", out + "/report.json"};
    if (ctx.params.contains("board")) {
        const Json& b = ctx.params["board"];
        for (const Json& one : b.is_array() ? b : Json::array({b})) {
            if (!one.is_string())
                throw InputError("params", "'board' must be \"WxH\" or a list of them");
            args.insert(args.end(), {"--board", one.get<std::string>()});
        }
    }
    if (ctx.params.contains("suggestions"))
        args.insert(args.end(), {"--suggestions", integer_arg(ctx.params, "suggestions", 1, 32)});
    if (ctx.params.contains("rounds"))
        args.insert(args.end(), {"--rounds", integer_arg(ctx.params, "rounds", 1, 100)});
    if (ctx.params.contains("explorations"))
        args.insert(args.end(), {"--explorations", integer_arg(ctx.params, "explorations", 1, 16)});
    if (ctx.params.contains("iterations"))
        args.insert(args.end(), {"--iterations", integer_arg(ctx.params, "iterations", 1, 100)});
    if (ctx.params.contains("resolution")) {
        const Json& v = ctx.params["resolution"];
        if (!v.is_number() || v.get<double>() < 0.1 || v.get<double>() > 50)
            throw InputError("params",
                             "'resolution' must be a number of mm per pixel in [0.1, 50]");
        args.insert(args.end(), {"--resolution", v.dump()});
    }
    for (const auto& [key, lo, hi] : {std::tuple{"kerf", 0.0, 20.0}, {"thickness", 1.0, 200.0}}) {
        if (!ctx.params.contains(key)) continue;
        const Json& v = ctx.params[key];
        if (!v.is_number() || v.get<double>() < lo || v.get<double>() > hi)
            throw InputError("params", std::string("'") + key + "' must be a number of mm in [" +
                                           Json(lo).dump() + ", " + Json(hi).dump() + "]");
        args.insert(args.end(), {std::string("--") + key, v.dump()});
    }
    if (ctx.params.contains("seed"))
        args.insert(args.end(), {"--seed", integer_arg(ctx.params, "seed", 0, 1 << 30)});
    ctx.run(args);
    return ctx.read_output_json("report.json");
}

}  // namespace

void register_jobs_furniture(Registry& r) {
    r.add({"furniture",
           "Furniture",
           run_furniture_job,
           Json{{"board", "2500x1250"},
                {"suggestions", 4},
                {"rounds", 2},
                {"explorations", 2},
                {"iterations", 2},
                {"resolution", 5}},
           {"furniture/bookshelf.json"}});
}

}  // namespace fab::server
