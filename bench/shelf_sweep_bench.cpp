// The sweep of issue 26: N seeded random 20-box walls (shelf/random_wall.h), each synthesised by
// the complete search; counts each outcome, checks every shelf found with the independent checker
// of tests/shelf/shelf_check.h and every impossibility claimed with the exact model (the
// backtracking over every (end, operation) pair, a larger budget) and, when a constraint class is
// named, a shelf without it.
// Usage: shelf_sweep_bench [N=2000] [first seed=1] [exact budget=20000] [search budget=4000]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "../tests/shelf/shelf_check.h"
#include "shelf/random_wall.h"
#include "shelf/search.h"

using namespace fab::shelf;

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

struct Tally {
    std::map<std::string, int> outcomes, constraints;
    int bad_shelves = 0, exact_confirmed = 0, exact_refuted = 0, exact_undecided = 0;
    int relaxation_checked = 0, relaxation_failed = 0, every_order = 0;
    double worst_seconds = 0, total_seconds = 0;
    long worst_seed = 0;
};

// The stuck region: the items whose planks lie within reach of the stuck item's (transitively),
// the other items kept as boxes to avoid.
Spec stuck_region(const Spec& spec, const std::string& stuck_names) {
    Shelf s = initial_shelf(spec);
    const double reach = SnapParams{}.max_extension + spec.plank.width;
    std::vector<int> in(spec.items.size(), 0);
    for (size_t k = 0; k < spec.items.size(); ++k)
        in[k] = stuck_names.find("'" + spec.items[k].name + "'") != std::string::npos;
    for (bool grew = true; grew;) {
        grew = false;
        for (size_t k = 0; k < spec.items.size(); ++k) {
            if (in[k]) continue;
            Box a = plank_box(s.planks[s.item_plank[k]], s.plank);
            for (size_t q = 0; q < spec.items.size() && !in[k]; ++q) {
                if (!in[q]) continue;
                Box b = plank_box(s.planks[s.item_plank[q]], s.plank);
                bool near = true;
                for (int ax = 0; ax < 2; ++ax)
                    near = near && b.min[ax] <= a.max[ax] + reach && a.min[ax] <= b.max[ax] + reach;
                if (near) in[k] = 1, grew = true;
            }
        }
    }
    Spec r = spec;
    r.items.clear();
    for (size_t k = 0; k < spec.items.size(); ++k) {
        if (in[k])
            r.items.push_back(spec.items[k]);
        else
            r.avoid.push_back({spec.items[k].name, spec.items[k].box});
    }
    return r;
}

// The exact model on a claimed impossibility, and the named constraint lifted.
void check_impossibility(const Spec& spec, const SearchResult& r, long budget, long seed,
                         Tally& t) {
    SearchParams exact;
    exact.all_branches = true;
    exact.node_limit = budget;
    exact.explain = false;
    exact.prune_dead_ends = false;
    Spec region = r.stuck_items.empty() ? spec : stuck_region(spec, r.stuck_items[0]);
    SearchResult e = synthesize_complete(region, exact);
    if (e.outcome == Outcome::Impossible) ++t.exact_confirmed;
    if (e.outcome == Outcome::Undecided) ++t.exact_undecided;
    if (e.found()) {
        ++t.exact_refuted;
        std::printf("seed %ld: impossibility refuted by the exact model\n", seed);
    }
    if (r.constraint.empty() || r.constraint == "items" || r.constraint == "stability") return;
    SearchParams q;
    q.explain = false;
    Spec lifted = relaxed(spec, r.constraint, q.synthesis);
    SearchResult l = synthesize_complete(lifted, q);
    ++t.relaxation_checked;
    if (!l.found() || !shelf_check::check(l.shelf).empty()) {
        ++t.relaxation_failed;
        std::printf("seed %ld: no shelf without %s\n", seed, r.constraint.c_str());
    }
}

}  // namespace

int main(int argc, char** argv) {
    long n = argc > 1 ? std::atol(argv[1]) : 2000, first = argc > 2 ? std::atol(argv[2]) : 1;
    long budget = argc > 3 ? std::atol(argv[3]) : 20000;
    SearchParams main_params;
    if (argc > 4) main_params.node_limit = std::atol(argv[4]);
    Tally t;
    for (long seed = first; seed < first + n; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed));
        double t0 = now();
        SearchResult r = synthesize_complete(spec, main_params);
        double dt = now() - t0;
        t.total_seconds += dt;
        if (dt > t.worst_seconds) t.worst_seconds = dt, t.worst_seed = seed;
        ++t.outcomes[outcome_name(r.outcome)];
        if (r.found()) {
            std::string bad = shelf_check::check(r.shelf);
            if (!bad.empty()) {
                ++t.bad_shelves;
                std::printf("seed %ld: %s\n", seed, bad.c_str());
            }
        } else {
            ++t.constraints[r.constraint];
            t.every_order += r.every_order;
            std::printf("seed %ld: %s: %s\n", seed, outcome_name(r.outcome), r.reason.c_str());
            if (r.outcome == Outcome::Impossible && budget > 0)
                check_impossibility(spec, r, budget, seed, t);
        }
    }
    std::printf("\n%ld walls (seeds %ld..%ld)\n", n, first, first + n - 1);
    for (auto& [k, v] : t.outcomes) std::printf("  %-12s %d\n", k.c_str(), v);
    for (auto& [k, v] : t.constraints)
        std::printf("  impossible or undecided by %s: %d\n", k.c_str(), v);
    std::printf("  impossibilities exhausted over every order: %d\n", t.every_order);
    std::printf("  shelves failing the independent check: %d\n", t.bad_shelves);
    std::printf("  impossibilities: exact model confirms %d, refutes %d, undecided %d\n",
                t.exact_confirmed, t.exact_refuted, t.exact_undecided);
    std::printf("  named constraint lifted: %d checked, %d without a shelf\n", t.relaxation_checked,
                t.relaxation_failed);
    std::printf("  synthesis: mean %.1f ms, worst %.1f ms (seed %ld)\n",
                1e3 * t.total_seconds / double(n), 1e3 * t.worst_seconds, t.worst_seed);
    return t.bad_shelves || t.exact_refuted || t.relaxation_failed ? 1 : 0;
}
