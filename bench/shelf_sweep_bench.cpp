// The sweep of issue 26: N seeded random 20-box walls (shelf/random_wall.h), each synthesised by
// the complete search; counts each outcome, checks every shelf found with the independent checker
// of tests/shelf/shelf_check.h and every impossibility claimed with the exact model (the
// backtracking over every (end, operation) pair, a larger budget) and, when a constraint class is
// named, a shelf without it. Usage: shelf_sweep_bench [N=2000] [first seed=1] [exact budget=20000]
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
    int relaxation_checked = 0, relaxation_failed = 0;
    double worst_seconds = 0, total_seconds = 0;
    long worst_seed = 0;
};

// The exact model on a claimed impossibility, and the named constraint lifted.
void check_impossibility(const Spec& spec, const SearchResult& r, long budget, long seed,
                         Tally& t) {
    SearchParams exact;
    exact.all_branches = true;
    exact.node_limit = budget;
    exact.explain = false;
    SearchResult e = synthesize_complete(spec, exact);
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
    Tally t;
    for (long seed = first; seed < first + n; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed));
        double t0 = now();
        SearchResult r = synthesize_complete(spec);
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
            std::printf("seed %ld: %s: %s\n", seed, outcome_name(r.outcome), r.reason.c_str());
            if (r.outcome == Outcome::Impossible) check_impossibility(spec, r, budget, seed, t);
        }
    }
    std::printf("\n%ld walls (seeds %ld..%ld)\n", n, first, first + n - 1);
    for (auto& [k, v] : t.outcomes) std::printf("  %-12s %d\n", k.c_str(), v);
    for (auto& [k, v] : t.constraints)
        std::printf("  impossible or undecided by %s: %d\n", k.c_str(), v);
    std::printf("  shelves failing the independent check: %d\n", t.bad_shelves);
    std::printf("  impossibilities: exact model confirms %d, refutes %d, undecided %d\n",
                t.exact_confirmed, t.exact_refuted, t.exact_undecided);
    std::printf("  named constraint lifted: %d checked, %d without a shelf\n", t.relaxation_checked,
                t.relaxation_failed);
    std::printf("  synthesis: mean %.1f ms, worst %.1f ms (seed %ld)\n",
                1e3 * t.total_seconds / double(n), 1e3 * t.worst_seconds, t.worst_seed);
    return t.bad_shelves || t.exact_refuted || t.relaxation_failed ? 1 : 0;
}
