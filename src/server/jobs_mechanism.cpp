// fabsynth-jobs: mechanism
// The Mechanism tab: a 2D scene (an uploaded .json/.phn/.phz or a scene object) through
// `fabsynth mechanism`: parts/*.stl, mechanism.3mf, frames.json (animated by the page), layout.svg.
#include "core/error.h"
#include "server/pipeline.h"

namespace fab::server {

namespace {

Json run_mechanism_job(JobContext& ctx) {
    std::string scene;
    for (const char* ext : {".json", ".phn", ".phz"})
        if (scene.empty()) scene = ctx.first_input(ext);
    if (scene.empty()) {
        if (!ctx.params.contains("scene") || !ctx.params["scene"].is_object())
            throw InputError("params",
                             "give 'scene' (an object) or upload a .json/.phn/.phz scene");
        scene = ctx.write_input_json("scene.json", ctx.params["scene"]);
    }
    std::string out = ctx.output_dir.string();
    std::vector<std::string> args = {"mechanism", scene,      "-o",
                                     out,         "--report", out + "/report.json"};
    if (ctx.params.contains("fit")) {
        if (!ctx.params["fit"].is_number() || ctx.params["fit"].get<double>() <= 0)
            throw InputError("params", "'fit' must be a positive number of mm");
        args.insert(args.end(), {"--fit", ctx.params["fit"].dump()});
    }
    ctx.run(args);
    return ctx.read_output_json("report.json");
}

}  // namespace

void register_jobs_mechanism(Registry& r) {
    r.add({"mechanism",
           "Mechanism",
           run_mechanism_job,
           Json{{"fit", 150}},
           {"mechanism/fourbar.json", "mechanism/crank_slider.json"}});
}

}  // namespace fab::server
