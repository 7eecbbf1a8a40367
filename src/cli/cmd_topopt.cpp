// `fabsynth topopt PROBLEM.json -o OUTDIR` and `fabsynth topopt --preset mbb ... -o OUTDIR`:
// SIMP topology optimisation, then outline extraction; writes density.png, outline.svg,
// outline.dxf and result.json into OUTDIR (and --report FILE.json).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "cli/commands.h"
#include "cli/parse_args.h"
#include "core/atomic_file.h"
#include "core/checked.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/memory_budget.h"
#include "core/outputs.h"
#include "core/progress.h"
#include "topopt/problem_json.h"
#include "topopt/topopt.h"

namespace fab::cli {

namespace {

struct TopoptArgs {
    std::string problem, preset, out, report, filter, solver = "auto", live;
    int nelx = 60, nely = 20, max_iter = 0, png_scale = 0, live_every = 5;
    double volfrac = 0, penal = 0, rmin = 0, tol = 0, seconds = 0;
};

// Bytes per element of a run (measured with CHOLMOD, the densest solver: the MBB preset peaks at
// 0.85 GB on 500 x 500 and 3.6 GB on 1000 x 1000 elements), so a grid too large is refused
// before it is allocated.
constexpr double kBytesPerElement = 3600;
constexpr int kMaxPngSide = 20000;  // pixels of density.png along its longer side

topopt::Problem make_problem(const TopoptArgs& a, CLI::App& app,
                             std::vector<std::vector<Vec2>>& anchors) {
    topopt::Problem p;
    if (!a.preset.empty()) {
        if (a.preset != "mbb")
            throw InputError("", "unknown preset '" + a.preset + "' (known: mbb)");
        if (!a.problem.empty())
            throw InputError("", "give either PROBLEM.json or --preset, not both");
        check_memory(kBytesPerElement * a.nelx * a.nely,
                     "--nelx " + std::to_string(a.nelx) + " --nely " + std::to_string(a.nely),
                     "--preset", "use a coarser grid");
        p = topopt::mbb_problem(a.nelx, a.nely, 0.5, 3.0, 1.5, topopt::Filter::Sensitivity);
        std::vector<Vec2> symmetry_edge;  // the x-fixed left edge is one support
        for (int j = 0; j <= p.nely; ++j) symmetry_edge.push_back(p.node_position(0, j));
        anchors = {symmetry_edge, {p.node_position(p.nelx, 0)}, {p.node_position(0, p.nely)}};
    } else {
        if (a.problem.empty())
            throw InputError("", "give a PROBLEM.json or --preset mbb (see --help)");
        if (app.count("--nelx") || app.count("--nely"))
            throw InputError(
                "", "--nelx/--nely apply to --preset only (a problem file gives its domain in mm)");
        p = topopt::read_problem(a.problem, &anchors);
    }
    if (app.count("--volfrac")) p.volfrac = a.volfrac, p.volfrac_schedule.clear();
    if (app.count("--penal")) p.penal = a.penal;
    if (app.count("--rmin")) p.rmin = a.rmin;
    if (app.count("--tol")) p.tol = a.tol;
    if (app.count("--filter")) p.filter = topopt::parse_filter(a.filter, "");
    if (app.count("--max-iter")) p.max_iter = a.max_iter;
    naming_input(a.preset.empty() ? a.problem : "--preset", [&] { topopt::validate(p); });
    return p;
}

double process_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

Json result_json(const topopt::Problem& p, const topopt::Result& r,
                 const topopt::Connectivity& conn, const Paths& outline) {
    Json j;
    j["nelx"] = p.nelx;
    j["nely"] = p.nely;
    j["element_size_mm"] = p.h;
    j["origin_mm"] = {p.origin.x, p.origin.y};
    j["filter"] = topopt::filter_name(p.filter);
    j["compliance"] = r.compliance;
    j["case_compliance"] = r.case_compliance;
    j["volume_fraction"] = r.volume_fraction;
    j["iterations"] = r.iterations;
    j["converged"] = r.converged;
    j["compliance_history"] = r.compliance_history;
    j["change_history"] = r.change_history;
    j["connected"] = conn.connected;
    j["components"] = conn.components;
    j["outline_area_mm2"] = area(outline);
    Json stages = Json::array();
    for (const auto& s : r.stages)
        stages.push_back(
            {{"volfrac", s.volfrac}, {"iterations", s.iterations}, {"compliance", s.compliance}});
    j["stages"] = stages;
    j["densities"] = r.densities;  // row-major, row 0 at the bottom (y up)
    return j;
}

void add_options(CLI::App& app, TopoptArgs& a) {
    app.add_option("problem", a.problem,
                   "problem file (JSON, millimetres; see docs/readme/topopt.md)");
    app.add_option("--preset", a.preset,
                   "built-in problem instead of a file: mbb (top88's MBB half-beam)");
    app.add_option("--nelx", a.nelx, "preset: elements along x")->check(CLI::Range(1, 100000));
    app.add_option("--nely", a.nely, "preset: elements along y")->check(CLI::Range(1, 100000));
    app.add_option("--volfrac", a.volfrac, "target volume fraction in (0, 1] (preset default 0.5)");
    app.add_option("--penal", a.penal, "SIMP penalty (default 3)");
    app.add_option("--rmin", a.rmin, "filter radius in elements (preset default 1.5)");
    app.add_option("--filter", a.filter,
                   "sensitivity | density | none (preset default sensitivity)");
    app.add_option("--max-iter", a.max_iter,
                   "stop after N iterations (default: 1000 preset, 200 file)");
    app.add_option("--tol", a.tol,
                   "stop when the max density change is at most this (default 0.01)");
    app.add_option("--solver", a.solver,
                   "auto (default: mgcg on large grids that halve, else cholmod) | cholmod | "
                   "mgcg (multigrid CG) | eigen");
    app.add_option("--png-scale", a.png_scale, "pixels per element in density.png (default: auto)");
    app.add_option("--seconds", a.seconds,
                   "time budget of the optimisation: stop after the iteration that passes it "
                   "(default: none, --max-iter bounds the run)");
    app.add_option("--report", a.report,
                   "write figures (compliance, volume_fraction, iterations, seconds)");
    app.add_option("--live", a.live,
                   "while optimising, keep FILE.json updated with the current densities "
                   "(iteration, nelx, nely, densities; replaced atomically)");
    app.add_option("--live-every", a.live_every, "iterations between --live updates (default 5)")
        ->check(CLI::Range(1, 100000));
    app.add_option("-o,--output", a.out, "output directory")->required();
}

topopt::Solver parse_solver(const std::string& name) {
    if (name == "eigen") return topopt::Solver::EigenLDLT;
    if (name == "mgcg") return topopt::Solver::Mgcg;
    if (name == "auto") return topopt::Solver::Auto;
    if (name == "cholmod") return topopt::Solver::Cholmod;
    throw InputError("", "--solver must be auto, cholmod, mgcg or eigen, got '" + name + "'");
}

int density_png_scale(const TopoptArgs& a, const topopt::Problem& p) {
    const int side = std::max(p.nelx, p.nely);
    const int scale = a.png_scale > 0 ? a.png_scale : std::max(1, std::min(8, 1200 / side));
    if (double(scale) * side > kMaxPngSide)
        throw InputError("--png-scale", std::to_string(scale) + " pixels per element make a " +
                                            std::to_string(long(scale) * side) +
                                            " pixel wide density.png (at most " +
                                            std::to_string(kMaxPngSide) + ")");
    return scale;
}

// The optimisation with a progress bar, the --seconds budget, and the live view (--live FILE or
// the server's preview) updated every --live-every iterations.
topopt::Result optimise_with_progress(const TopoptArgs& a, const topopt::Problem& p,
                                      const topopt::Options& options) {
    long budget = long(p.max_iter) * long(std::max<size_t>(1, p.volfrac_schedule.size()));
    Progress bar("topopt", budget);
    char note[128];
    std::vector<double> history;  // the live view's compliance curve, one per iteration
    Stopwatch clock;
    return naming_input(a.preset.empty() ? a.problem : "--preset", [&] {
        return topopt::optimize(p, options, [&](const topopt::Iteration& it) {
            std::snprintf(note, sizeof note, "it %d  c %.4f  vol %.3f  ch %.3f", it.iteration,
                          it.compliance, it.volume, it.change);
            history.push_back(it.compliance);
            const bool due =
                it.densities && (it.iteration == 1 || it.iteration % a.live_every == 0);
            if (due && (!a.live.empty() || preview_wanted())) {
                Json live = {{"iteration", it.iteration},
                             {"compliance", it.compliance},
                             {"compliance_history", history},
                             {"nelx", p.nelx},
                             {"nely", p.nely},
                             {"densities", *it.densities}};
                if (!a.live.empty()) write_json_file(a.live, live);
                send_preview(live.dump());
            }
            bar.set(it.iteration);
            bar.set_note(note);
            return !(a.seconds > 0 && clock.seconds() > a.seconds);
        });
    });
}

struct RunSeconds {
    double cpu_optimize = 0, postprocess = 0, total = 0;
};

Json report_json(const topopt::Problem& p, const topopt::Options& options, const topopt::Result& r,
                 const topopt::Connectivity& conn, const RunSeconds& seconds) {
    Json rep;
    rep["compliance"] = r.compliance;
    rep["first_compliance"] = r.compliance_history.empty() ? 0.0 : r.compliance_history.front();
    rep["volume_fraction"] = r.volume_fraction;
    rep["iterations"] = r.iterations;
    rep["converged"] = r.converged;
    rep["connected"] = conn.connected;
    rep["elements"] = p.elements();
    rep["load_cases"] = p.loads.size();
    const topopt::Solver used = topopt::resolve_solver(p, options.solver);
    rep["solver"] = used == topopt::Solver::Mgcg        ? "mgcg"
                    : used == topopt::Solver::EigenLDLT ? "eigen"
                                                        : "cholmod";
    const double optimise = r.seconds - r.setup_seconds;
    rep["seconds"] = {{"setup", r.setup_seconds},
                      {"optimize", optimise},
                      {"per_iteration", r.iterations ? optimise / r.iterations : 0.0},
                      {"cpu_optimize", seconds.cpu_optimize},
                      {"postprocess", seconds.postprocess},
                      {"total", seconds.total}};
    return rep;
}

}  // namespace

int run_topopt(const Args& args) {
    CLI::App app{
        "fabsynth topopt: 2D SIMP topology optimisation (minimum compliance, top88 formulation)",
        "fabsynth topopt"};
    TopoptArgs a;
    add_options(app, a);
    if (!parse_args(app, args, "topopt")) return 0;
    if (app.count("--seconds")) checked(a.seconds, {0, 1e7, true}, "--seconds");
    checked_int(a.png_scale, 0, kMaxPngSide, "--png-scale");
    Stopwatch total;
    // Every output checked before the work starts; OUTDIR is built aside and moved in at the end.
    Outputs outputs(a.problem.empty() ? std::vector<std::string>{} : std::vector{a.problem});
    const std::string dir = outputs.dir(a.out) + "/";
    const std::string report_path = a.report.empty() ? "" : outputs.file(a.report);
    if (!a.live.empty()) check_output_file(a.live, {a.problem});
    std::vector<std::vector<Vec2>> anchors;  // supports and loads, one group each
    topopt::Problem p = make_problem(a, app, anchors);
    const int scale = density_png_scale(a, p);
    topopt::Options options;
    options.solver = parse_solver(a.solver);

    const double cpu_start = process_cpu_seconds();
    topopt::Result r = optimise_with_progress(a, p, options);
    RunSeconds seconds;
    seconds.cpu_optimize = process_cpu_seconds() - cpu_start;
    Stopwatch post;
    Paths shape = topopt::outline(p, r.densities);
    topopt::Connectivity conn = topopt::check_group_connectivity(p, r.densities, anchors);
    write_png(dir + "density.png", topopt::density_image(p, r.densities, scale));
    write_file_atomic(dir + "outline.svg", topopt::outline_svg(p, shape));
    write_file_atomic(dir + "outline.dxf", topopt::outline_dxf(p, shape));
    write_json_file(dir + "result.json", result_json(p, r, conn, shape));
    seconds.postprocess = post.seconds();
    seconds.total = total.seconds();
    if (!a.report.empty()) write_json_file(report_path, report_json(p, options, r, conn, seconds));
    outputs.commit();
    std::printf(
        "compliance %.4f after %d iterations%s, volume %.4f, %s; wrote %s{density.png,outline.svg,"
        "outline.dxf,result.json}\n",
        r.compliance, r.iterations, r.converged ? " (converged)" : "", r.volume_fraction,
        conn.connected ? "supports and loads connected" : "NOT connected", (a.out + "/").c_str());
    return 0;
}

}  // namespace fab::cli
