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
#include "core/error.h"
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
    int no_plank_proven = 0, no_plank_unproven = 0;
    double worst_seconds = 0, total_seconds = 0;
    long sag_pillars = 0, sag_failing_walls = 0;
    long worst_seed = 0;
};

// The stuck region: the items whose planks lie within reach of the stuck item's (transitively),
// the other items kept as boxes to avoid.
Spec stuck_region(const Spec& spec, const std::string& stuck_names) {
    SynthesisParams flush;
    flush.end_margin = 0;
    Shelf s;
    try {
        s = initial_shelf(spec);
    } catch (const fab::InputError&) {
        s = initial_shelf(spec, flush);  // as the search does
    }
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

// Every plank that fits under `it` alone (as above, 1 mm steps across the width).
std::vector<Box> planks_under(const Spec& spec, const Item& it) {
    std::vector<Box> out;
    const double W = spec.plank.width, T = spec.plank.thickness;
    for (int la : {0, 1}) {
        int wa = 1 - la;
        for (double low = it.box.max[wa] - W; low <= it.box.min[wa] + 1e-9; low += 1) {
            Box b;
            b.min[la] = it.box.min[la];
            b.max[la] = std::max(it.box.max[la], it.box.min[la] + 50);
            b.min[wa] = low;
            b.max[wa] = low + W;
            b.min.z = it.box.min.z - T;
            b.max.z = it.box.min.z;
            bool ok = true;
            if (spec.has_room)
                for (int k = 0; k < 3; ++k)
                    ok = ok && b.min[k] >= spec.room.min[k] - 1e-9 &&
                         b.max[k] <= spec.room.max[k] + 1e-9;
            for (const Item& o : spec.items) ok = ok && !overlaps(b, o.box);
            for (const Zone& z : spec.avoid) ok = ok && !overlaps(b, z.box);
            if (ok) out.push_back(b);
        }
    }
    return out;
}

// "cut into the plank of 'j'": no plank under i and plank under j that miss each other (or one
// plank under both, which the synthesis would have tried: not counted here).
bool pair_conflict_proven(const Spec& spec, const Item& i, const Item& j) {
    for (const Box& a : planks_under(spec, i))
        for (const Box& b : planks_under(spec, j))
            if (!overlaps(a, b)) return false;
    return true;
}

void exact_check(const Spec& spec, const SearchResult& r, long budget, long seed, Tally& t);
void lift_check(const Spec& spec, const SearchResult& r, long seed, Tally& t);

// The exact model on a claimed impossibility, and the named constraint lifted.
void check_impossibility(const Spec& spec, const SearchResult& r, long budget, long seed,
                         Tally& t) {
    if (r.reason.find("a plank under it would cut into") != std::string::npos) {
        const Item *stuck = nullptr, *other = nullptr;
        for (const Item& it : spec.items) {
            if (r.reason.find("item '" + it.name + "' cannot") != std::string::npos) stuck = &it;
            if (r.reason.find("plank of '" + it.name + "'") != std::string::npos) other = &it;
        }
        bool proven = stuck && (other ? pair_conflict_proven(spec, *stuck, *other)
                                      : planks_under(spec, *stuck).empty());
        ++(proven ? t.no_plank_proven : t.no_plank_unproven);
        if (!proven) std::printf("seed %ld: not proven by the positions of the planks\n", seed);
        return;
    }
    if (budget > 0) exact_check(spec, r, budget, seed, t);
    lift_check(spec, r, seed, t);
}

// The exact model: every order of the operations, no end given up early, on the stuck region.
void exact_check(const Spec& spec, const SearchResult& r, long budget, long seed, Tally& t) {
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
}

// The named constraint lifted: a shelf that passes the independent check.
void lift_check(const Spec& spec, const SearchResult& r, long seed, Tally& t) {
    if (r.constraint.empty() || r.constraint == "items" || r.constraint == "stability") return;
    SearchParams q;
    q.explain = false;
    q.props = false;
    q.node_limit = 300;  // as the explanation itself
    Spec lifted = relaxed(spec, r.constraint, q.synthesis);
    SearchResult l = synthesize_complete(lifted, q);
    ++t.relaxation_checked;
    if (!l.found() || !shelf_check::check(l.shelf).empty()) {
        ++t.relaxation_failed;
        std::printf("seed %ld: no shelf without %s\n", seed, r.constraint.c_str());
    }
}

void summary(const Tally& t, long n, long first) {
    std::printf("\n%ld walls (seeds %ld..%ld)\n", n, first, first + n - 1);
    for (auto& [k, v] : t.outcomes) std::printf("  %-12s %d\n", k.c_str(), v);
    for (auto& [k, v] : t.constraints)
        std::printf("  impossible or undecided by %s: %d\n", k.c_str(), v);
    std::printf("  impossibilities exhausted over every order: %d\n", t.every_order);
    std::printf("  shelves failing the independent check: %d\n", t.bad_shelves);
    std::printf("  no plank under an item: proven over every position %d, not proven %d\n",
                t.no_plank_proven, t.no_plank_unproven);
    std::printf("  other impossibilities: exact model confirms %d, refutes %d, undecided %d\n",
                t.exact_confirmed, t.exact_refuted, t.exact_undecided);
    std::printf("  named constraint lifted: %d checked, %d without a shelf\n", t.relaxation_checked,
                t.relaxation_failed);
    std::printf("  synthesis: mean %.1f ms, worst %.1f ms (seed %ld)\n",
                1e3 * t.total_seconds / double(n), 1e3 * t.worst_seconds, t.worst_seed);
    std::printf("  sag: %ld props added, %ld walls with a span past the limit left\n",
                t.sag_pillars, t.sag_failing_walls);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    long n = argc > 1 ? std::atol(argv[1]) : 2000, first = argc > 2 ? std::atol(argv[2]) : 1;
    long budget = argc > 3 ? std::atol(argv[3]) : 20000;
    SearchParams main_params;
    if (argc > 4) main_params.node_limit = std::atol(argv[4]);
    if (argc > 5) main_params.synthesis.end_margin = std::atof(argv[5]);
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
            t.sag_pillars += r.sag_pillars;
            t.sag_failing_walls += r.sag_failing > 0;
            std::string bad = shelf_check::check(r.shelf);
            if (!bad.empty()) {
                ++t.bad_shelves;
                std::printf("seed %ld: %s\n", seed, bad.c_str());
            }
        } else {
            ++t.constraints[r.constraint];
            t.every_order += r.every_order;
            std::printf("seed %ld: %s: %s\n", seed, outcome_name(r.outcome), r.reason.c_str());
            if (r.outcome == Outcome::Impossible) check_impossibility(spec, r, budget, seed, t);
        }
        if ((seed - first + 1) % 100 == 0 && seed - first + 1 < n)
            summary(t, seed - first + 1, first);
    }
    summary(t, n, first);
    return t.bad_shelves || t.exact_refuted || t.relaxation_failed ? 1 : 0;
}
