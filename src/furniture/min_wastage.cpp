#include "furniture/min_wastage.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "furniture/improve_design.h"
#include "furniture/orderings.h"

namespace fab::furniture {

namespace {

struct TaskResult {
    Suggestion explored;  // the design as it came in, with its best order
    Suggestion improved;
    long dockings = 0, slides = 0;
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

}  // namespace

MinWastageResult min_wastage(const Design& design, const std::vector<Board>& boards,
                             const MinWastageParams& params, const MinWastageProgress& progress) {
    MinWastageResult result;
    const ExplorationParams& ep = params.exploration;
    std::vector<Suggestion> kept;
    {
        DesignModel model(design);
        Explorer ex(model, boards, ep, identity_order(int(design.parts.size())), Rng(params.seed));
        Suggestion s{model.initial(), ex.order, ex.dock(model.initial()), {}};
        result.usage_identity = s.usage();
        result.initial = s;
        kept.push_back(s);
    }
    const int T = std::max(1, params.explorations);
    long planned = 0, done = 0;
    {
        long n = 1;
        for (int g = 0; g < params.rounds; ++g)
            planned += n * T, n = std::min<long>(params.keep, n * T + n);
    }
    // The honest baseline: the starting design itself given the same packing effort as any one
    // suggestion's lineage (G rounds of T ExploreOrderings each), so that "usage before" and
    // "usage after" differ by design changes only (Table 2.1 compares designs, not orders).
    {
        const int B = std::max(1, params.rounds) * T;
        std::vector<OrderedLayout> base(B);
        tbb::parallel_for(0, B, [&](int b) {
            DesignModel model(design);
            Explorer ex(model, boards, ep, identity_order(int(design.parts.size())),
                        Rng(derive_seed(params.seed, 0x5eed0000u + std::uint64_t(b))));
            base[b] = explore_orderings(ex.rasters(model.initial()), ex.order, boards, ep.docking,
                                        {}, ex.rng);
        });
        for (OrderedLayout& o : base)
            if (o.layout.ok && o.layout.wastage() < result.initial.layout.wastage() - 1e-12)
                result.initial = {result.initial.x, o.order, o.layout, {}};
        kept = {result.initial};
    }
    std::mutex mutex;
    double best_usage = result.initial.usage();
    for (int g = 0; g < params.rounds; ++g) {
        const int tasks = int(kept.size()) * T;
        std::vector<TaskResult> out(tasks);
        tbb::parallel_for(0, tasks, [&](int task) {
            const Suggestion& from = kept[task / T];
            DesignModel model(design);
            Rng rng(derive_seed(params.seed, std::uint64_t(g) * 100003u + std::uint64_t(task)));
            Explorer ex(model, boards, ep, from.order, rng);
            OrderedLayout o =
                explore_orderings(ex.rasters(from.x), from.order, boards, ep.docking, {}, ex.rng);
            ex.order = o.order;
            TaskResult& r = out[task];
            r.explored = {from.x, o.order, o.layout, {}};
            if (o.layout.wastage() > from.layout.wastage() && from.order == o.order)
                r.explored = from;
            DesignState start{from.x, o.layout};
            DesignState best = improve_design(ex, start);
            r.improved = {best.x, ex.order, best.layout, {}};
            r.dockings = ex.dockings, r.slides = ex.slides;
            std::lock_guard<std::mutex> lock(mutex);
            ++done;
            best_usage = std::max({best_usage, r.improved.usage(), r.explored.usage()});
            if (progress) progress(done, planned, best_usage);
        });
        std::vector<Suggestion> all = kept;
        for (TaskResult& r : out) {
            all.push_back(r.explored);
            all.push_back(r.improved);
            result.dockings += r.dockings;
            result.slides += r.slides;
            ++result.tasks;
        }
        kept = keep_bests(std::move(all), params.keep);
    }
    // Each suggestion leaves with its finished plan, so that writing it decides nothing.
    tbb::parallel_for(size_t(0), kept.size(), [&](size_t k) {
        Suggestion& s = kept[k];
        s.plan = make_final_plan(design, boards, ep, s.x, s.order, s.layout);
    });
    result.suggestions = kept;
    return result;
}

}  // namespace fab::furniture
