#include "furniture/min_wastage.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>

#include "furniture/improve_design.h"
#include "furniture/orderings.h"

namespace fab::furniture {

namespace {

struct TaskResult {
    Suggestion explored;  // the design as it came in, with its best order
    Suggestion improved;
    long dockings = 0, slides = 0;
    bool done = false;  // false: not started (the time limit had passed)
};

// KeepBests: the K smallest wastages, distinct designs, ties by earlier index.
std::vector<Suggestion> keep_bests(std::vector<Suggestion> all, int k) {
    std::stable_sort(all.begin(), all.end(), [](const Suggestion& a, const Suggestion& b) {
        return a.layout.wastage() < b.layout.wastage() - 1e-12;
    });
    std::vector<Suggestion> kept;
    for (Suggestion& s : all) {
        if (int(kept.size()) >= k) break;
        bool same = false;
        for (const Suggestion& t : kept)
            same = same || (t.x == s.x && std::abs(t.usage() - s.usage()) < 1e-12);
        if (!same && s.layout.ok) kept.push_back(std::move(s));
    }
    return kept;
}

// The shared state of one run: its clock, the deadlines of its two stages, the progress.
struct Run {
    Run(const Design& d, const std::vector<Board>& b, const MinWastageParams& p,
        const MinWastageProgress& f)
        : design(d), boards(b), params(p), progress(f) {}
    const Design& design;
    const std::vector<Board>& boards;
    const MinWastageParams& params;
    const MinWastageProgress& progress;
    Stopwatch clock;
    Deadline search, exact;
    std::mutex mutex;
    double best_usage = 0;
    void report(const char* stage, long done, long planned) {
        if (progress) progress({stage, done, planned, best_usage, clock.seconds()});
    }
};

// The search gets most of a time limit; the exact repacking of the kept plans the rest but a
// margin for writing the files.
void set_deadlines(Run& run) {
    const double s = run.params.seconds;
    if (!(s > 0)) return;
    run.search = {&run.clock, (run.params.repack.enabled ? 0.75 : 0.9) * s};
    run.exact = {&run.clock, 0.9 * s};
}

// Algorithm 2, line 1: the starting design docked in the identity order.
Suggestion identity_suggestion(const Run& run) {
    DesignModel model(run.design);
    Explorer ex(model, run.boards, run.params.exploration,
                identity_order(int(run.design.parts.size())), Rng(run.params.seed));
    return {model.initial(), ex.order, ex.dock(model.initial()), {}};
}

// The honest baseline: the starting design itself given the same packing effort as any one
// suggestion's lineage (G rounds of T ExploreOrderings each), so that "usage before" and
// "usage after" differ by design changes only (Table 2.1 compares designs, not orders).
Suggestion same_effort_baseline(const Run& run, Suggestion initial, int T) {
    const MinWastageParams& p = run.params;
    const int B = std::max(1, p.rounds) * T;
    std::vector<OrderedLayout> base(B);
    OrderingsParams op;
    op.deadline = run.search;
    tbb::parallel_for(0, B, [&](int b) {
        DesignModel model(run.design);
        Explorer ex(model, run.boards, p.exploration, identity_order(int(run.design.parts.size())),
                    Rng(derive_seed(p.seed, 0x5eed0000u + std::uint64_t(b))));
        base[b] = explore_orderings(ex.rasters(model.initial()), ex.order, run.boards,
                                    p.exploration.docking, op, ex.rng);
    });
    for (OrderedLayout& o : base)
        if (o.layout.ok && o.layout.wastage() < initial.layout.wastage() - 1e-12)
            initial = {initial.x, o.order, o.layout, {}};
    return initial;
}

// One exploration task of round g: ExploreOrderings from the kept design's order, then
// ImproveDesign from the order found.
TaskResult explore_task(Run& run, const Suggestion& from, int g, int task) {
    const MinWastageParams& p = run.params;
    TaskResult r;
    if (run.search.passed()) return r;
    DesignModel model(run.design);
    Rng rng(derive_seed(p.seed, std::uint64_t(g) * 100003u + std::uint64_t(task)));
    Explorer ex(model, run.boards, p.exploration, from.order, rng);
    ex.deadline = run.search;
    OrderingsParams op;
    op.deadline = run.search;
    OrderedLayout o = explore_orderings(ex.rasters(from.x), from.order, run.boards,
                                        p.exploration.docking, op, ex.rng);
    ex.order = o.order;
    r.explored = {from.x, o.order, o.layout, {}};
    if (o.layout.wastage() > from.layout.wastage() && from.order == o.order) r.explored = from;
    DesignState best = improve_design(ex, {from.x, o.layout});
    r.improved = {best.x, ex.order, best.layout, {}};
    r.dockings = ex.dockings, r.slides = ex.slides;
    r.done = true;
    return r;
}

long planned_tasks(const MinWastageParams& p, int T) {
    long planned = 0, n = 1;
    for (int g = 0; g < p.rounds; ++g) planned += n * T, n = std::min<long>(p.keep, n * T + n);
    return planned;
}

// The G rounds of Algorithm 2 from `kept` (the baseline); the K best designs met.
std::vector<Suggestion> search_rounds(Run& run, std::vector<Suggestion> kept, int T,
                                      MinWastageResult& result) {
    long done = 0;
    for (int g = 0; g < run.params.rounds && !run.search.passed(); ++g) {
        const int tasks = int(kept.size()) * T;
        std::vector<TaskResult> out(tasks);
        tbb::parallel_for(0, tasks, [&](int task) {
            TaskResult r = explore_task(run, kept[task / T], g, task);
            std::lock_guard<std::mutex> lock(run.mutex);
            if (!r.done) return;
            ++done;
            run.best_usage = std::max({run.best_usage, r.improved.usage(), r.explored.usage()});
            run.report("search", done, result.tasks_planned);
            out[task] = std::move(r);
        });
        std::vector<Suggestion> all = kept;
        for (TaskResult& r : out) {
            if (!r.done) continue;
            all.push_back(r.explored);
            all.push_back(r.improved);
            result.dockings += r.dockings;
            result.slides += r.slides;
            ++result.tasks;
        }
        kept = keep_bests(std::move(all), run.params.keep);
    }
    return kept;
}

// Each suggestion leaves with its finished plan (so that writing it decides nothing): the
// raster layout's, each board repacked by the exact engine where that uses less; the
// suggestions are then ranked by the usage of their plans.
void finish_plans(Run& run, std::vector<Suggestion>& kept, MinWastageResult& result) {
    const MinWastageParams& p = run.params;
    std::vector<BoardMm> mm;
    for (const Board& b : run.boards)
        mm.push_back({b.w * p.exploration.pixel, b.h * p.exploration.pixel});
    RepackParams rp = p.repack;
    rp.kerf = p.exploration.kerf;
    rp.seed = derive_seed(p.seed, 0xe7ac7u);
    std::vector<RepackStats> stats(kept.size());
    long done = 0;
    run.best_usage = 0;
    tbb::parallel_for(size_t(0), kept.size(), [&](size_t k) {
        Suggestion& s = kept[k];
        s.plan = make_final_plan(run.design, run.boards, p.exploration, s.x, s.order, s.layout);
        s.plan = repack_boards(s.plan, mm, rp, run.exact, &stats[k]);
        std::lock_guard<std::mutex> lock(run.mutex);
        run.best_usage = std::max(run.best_usage, s.plan.usage);
        run.report("exact", ++done, long(kept.size()));
    });
    for (size_t k = 0; k < kept.size(); ++k) {
        result.repacks += stats[k].tried;
        result.boards_repacked += stats[k].kept;
    }
    std::stable_sort(kept.begin(), kept.end(), [](const Suggestion& a, const Suggestion& b) {
        return a.plan.usage > b.plan.usage + 1e-12;
    });
}

int boards_with_parts(const Suggestion& s) {
    std::vector<char> used;
    for (const Placement& p : s.layout.parts)
        if (p.board >= 0)
            used.resize(std::max(used.size(), size_t(p.board) + 1)), used[p.board] = 1;
    return int(std::count(used.begin(), used.end(), 1));
}

std::string stop_reason(const Run& run, const MinWastageResult& r) {
    char buf[240];
    if (!r.time_limit_hit) {
        std::snprintf(buf, sizeof buf,
                      "finished: %ld exploration tasks, %d boards repacked exactly", r.tasks,
                      r.repacks);
        return buf;
    }
    std::snprintf(buf, sizeof buf,
                  "time limit of %.6g s: %ld of at most %ld exploration tasks finished, exact "
                  "repacking of %d of %d boards",
                  run.params.seconds, r.tasks, r.tasks_planned, r.repacks, r.repacks_planned);
    return buf;
}

}  // namespace

MinWastageResult min_wastage(const Design& design, const std::vector<Board>& boards,
                             const MinWastageParams& params, const MinWastageProgress& progress) {
    MinWastageResult result;
    Run run(design, boards, params, progress);
    set_deadlines(run);
    const int T = std::max(1, params.explorations);
    result.tasks_planned = planned_tasks(params, T);
    result.initial = identity_suggestion(run);
    result.usage_identity = result.initial.usage();
    result.initial = same_effort_baseline(run, result.initial, T);
    run.best_usage = result.initial.usage();
    std::vector<Suggestion> kept = search_rounds(run, {result.initial}, T, result);
    result.time_limit_hit = run.search.passed();
    if (params.repack.enabled)
        for (const Suggestion& s : kept) result.repacks_planned += boards_with_parts(s);
    finish_plans(run, kept, result);
    result.time_limit_hit = result.time_limit_hit || result.repacks < result.repacks_planned;
    result.stop = stop_reason(run, result);
    result.suggestions = std::move(kept);
    return result;
}

}  // namespace fab::furniture
