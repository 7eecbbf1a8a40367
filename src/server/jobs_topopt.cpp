// fabsynth-jobs: topopt
// The Topopt tab: a problem (JSON object as in docs/readme/topopt.md, an uploaded .json, or the
// MBB preset) through `fabsynth topopt`, so the downloads are the command line's own files.
// Progress (and the compliance the page plots) comes from the command's fab::Progress, passed on
// by the job process's progress sink (job_runner.cpp).
#include "core/error.h"
#include "server/pipeline.h"

namespace fab::server {

namespace {

// top88's MBB half-beam in millimetres: 60 x 20 elements of 1 mm, roller on the left edge,
// support at the bottom right, unit load down at the top left.
Json mbb_example() {
    return {{"problem",
             {{"domain", {{"width", 60}, {"height", 20}}},
              {"element_size", 1},
              {"volfrac", 0.5},
              {"penal", 3},
              {"rmin", 1.5},
              {"filter", "sensitivity"},
              {"max_iter", 200},
              {"supports", Json::array({{{"segment", {{0, 0}, {0, 20}}}, {"fix", "x"}},
                                        {{"point", {60, 0}}, {"fix", "y"}}})},
              {"loads", Json::array({{{"case", 0}, {"point", {0, 20}}, {"force", {0, -1}}}})}}}};
}

Json run_topopt_job(JobContext& ctx) {
    std::string problem = ctx.first_input(".json");
    if (problem.empty()) {
        if (!ctx.params.contains("problem") || !ctx.params["problem"].is_object())
            throw InputError("params", "give 'problem' (an object) or upload a problem .json");
        problem = ctx.write_input_json("problem.json", ctx.params["problem"]);
    }
    std::string out = ctx.output_dir.string();
    // The densities every 5 iterations reach the page as the job's preview (fab::send_preview).
    ctx.run({"topopt", problem, "-o", out, "--report", out + "/report.json"});
    return ctx.read_output_json("report.json");
}

}  // namespace

void register_jobs_topopt(Registry& r) {
    r.add({"topopt", "Topopt", run_topopt_job, mbb_example(), {}});
}

}  // namespace fab::server
