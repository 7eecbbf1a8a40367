// The sweep of issue 26: N seeded random 20-box walls (shelf/random_wall.h), each synthesised by
// the complete search (as `fabsynth shelf` runs it: SearchParams defaults, bounded by work); counts
// each outcome and checks every shelf found with the independent checker of
// tests/shelf/shelf_check.h. Impossibility is only claimed with a proof of the exact model
// (shelf/support_proof.h) or of initial_shelf (no plank fits under an item); each proof is checked
// again here: the search run without the proof must not find a shelf (4x the nodes, twice the
// work), nor the table's builder hold every end (build_from_grounding, without a budget), and a
// "no plank fits" claim is re-proven over every position at 1 mm steps. It also counts the walls
// whose boxes overlap in plan (the premise of "one plank under each box on two pillars to the
// floor") and those where that naive shelf passes the independent check.
// Usage: shelf_sweep_bench [N=2000] [first seed=1] [recheck proofs=1] [one line per wall=0]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>

#include "../tests/shelf/shelf_check.h"
#include "core/error.h"
#include "shelf/feasibility.h"
#include "shelf/random_wall.h"
#include "shelf/search.h"
#include "shelf/support_proof.h"
#include "shelf/synthesis.h"

using namespace fab::shelf;

namespace {

double cpu_now() {  // the thread's CPU time, as SearchParams::seconds bounds it
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

struct Tally {
    std::map<std::string, int> outcomes, constraints, undecided;
    int bad_shelves = 0, proofs_rechecked = 0, proofs_refuted = 0, claims_unproven = 0;
    int no_plank_proven = 0, no_plank_unproven = 0;
    int stacked_in_plan = 0, naive_holds = 0, naive_holds_unstacked = 0;
    double worst_seconds = 0, total_seconds = 0, worst_cpu = 0, total_cpu = 0;
    long sag_pillars = 0, sag_failing_walls = 0;
    long worst_seed = 0, worst_cpu_seed = 0;
};

// Two items whose footprints (seen from above) overlap.
bool stacked(const Spec& spec) {
    for (size_t i = 0; i < spec.items.size(); ++i)
        for (size_t j = i + 1; j < spec.items.size(); ++j) {
            const Box &a = spec.items[i].box, &b = spec.items[j].box;
            if (std::min(a.max.x, b.max.x) - std::max(a.min.x, b.min.x) > 0.01 &&
                std::min(a.max.y, b.max.y) - std::max(a.min.y, b.min.y) > 0.01)
                return true;
        }
    return false;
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

// The table's builder too, with no budget but its own table cap (it grows planks and lays bridges
// the backtracking never tries): on a proven wall it must not hold every end without collisions.
bool builder_refutes(const Spec& spec) {
    for (double margin : {18.0, 0.0}) {
        SynthesisParams sp;
        sp.end_margin = margin;
        Shelf start, built;
        try {
            start = initial_shelf(spec, sp);
        } catch (const fab::InputError&) {
            continue;
        }
        if (!build_from_grounding(start, sp.snap, built)) continue;
        Assessment a = assess(built);
        if (a.collisions == 0 && a.ends_held) return true;
    }
    return false;
}

// A proof of the exact model, checked against the search run without it and the builder.
void recheck_proof(const Spec& spec, long seed, Tally& t) {
    if (builder_refutes(spec)) {
        ++t.proofs_refuted;
        std::printf("seed %ld: the table's builder held every end\n", seed);
    }
    SearchParams q;
    q.prove = false;
    q.explain = false;
    q.props = false;
    q.node_limit = 4 * SearchParams{}.node_limit;
    q.work_limit = 2 * SearchParams{}.work_limit;  // deterministic, about 1.7 s of CPU
    SearchResult r = synthesize_complete(spec, q);
    ++t.proofs_rechecked;
    if (r.found()) {
        ++t.proofs_refuted;
        std::printf("seed %ld: the search without the proof found a shelf\n", seed);
    }
}

void check_impossibility(const Spec& spec, const SearchResult& r, long seed, bool recheck,
                         Tally& t) {
    if (r.reason.find("a plank under it would cut into") == std::string::npos) {
        if (recheck) recheck_proof(spec, seed, t);
        return;
    }
    const Item *stuck = nullptr, *other = nullptr;
    for (const Item& it : spec.items) {
        if (r.reason.find("item '" + it.name + "' cannot") != std::string::npos) stuck = &it;
        if (r.reason.find("plank of '" + it.name + "'") != std::string::npos) other = &it;
    }
    bool proven = stuck && (other ? pair_conflict_proven(spec, *stuck, *other)
                                  : planks_under(spec, *stuck).empty());
    ++(proven ? t.no_plank_proven : t.no_plank_unproven);
    if (!proven) std::printf("seed %ld: not proven by the positions of the planks\n", seed);
}

void summary(const Tally& t, long n, long first) {
    std::printf("\n%ld walls (seeds %ld..%ld)\n", n, first, first + n - 1);
    for (auto& [k, v] : t.outcomes) std::printf("  %-12s %d\n", k.c_str(), v);
    for (auto& [k, v] : t.constraints) std::printf("  impossible by %s: %d\n", k.c_str(), v);
    for (auto& [k, v] : t.undecided) std::printf("  undecided, %s: %d\n", k.c_str(), v);
    std::printf("  shelves failing the independent check: %d\n", t.bad_shelves);
    std::printf("  impossibilities not proven by the exact model: %d\n", t.claims_unproven);
    std::printf("  proofs rechecked by the search without them: %d, refuted %d\n",
                t.proofs_rechecked, t.proofs_refuted);
    std::printf("  no plank under an item: proven over every position %d, not proven %d\n",
                t.no_plank_proven, t.no_plank_unproven);
    std::printf(
        "  walls with items overlapping in plan: %d; naive shelf (pillars to the floor) "
        "holds %d (%d of the others)\n",
        t.stacked_in_plan, t.naive_holds, t.naive_holds_unstacked);
    std::printf("  synthesis wall: mean %.1f ms, worst %.1f ms (seed %ld)\n",
                1e3 * t.total_seconds / double(n), 1e3 * t.worst_seconds, t.worst_seed);
    std::printf("  synthesis CPU:  mean %.1f ms, worst %.1f ms (seed %ld)\n",
                1e3 * t.total_cpu / double(n), 1e3 * t.worst_cpu, t.worst_cpu_seed);
    std::printf("  sag: %ld props added, %ld walls with a span past the limit left\n",
                t.sag_pillars, t.sag_failing_walls);
    std::fflush(stdout);
}

}  // namespace

const char* undecided_kind(const SearchResult& r) {
    if (r.out_of_time) return "work budget out";
    if (r.exhausted) return "pruned search exhausted, no proof";
    return "node limit of every phase out";
}

int main(int argc, char** argv) {
    long n = argc > 1 ? std::atol(argv[1]) : 2000, first = argc > 2 ? std::atol(argv[2]) : 1;
    bool recheck = argc > 3 ? std::atol(argv[3]) != 0 : true;
    bool per_wall = argc > 4 && std::atol(argv[4]) != 0;
    Tally t;
    for (long seed = first; seed < first + n; ++seed) {
        Spec spec = random_wall(std::uint64_t(seed));
        bool in_plan = stacked(spec);
        t.stacked_in_plan += in_plan;
        bool naive = shelf_check::check(naive_shelf(spec)).empty();
        t.naive_holds += naive;
        t.naive_holds_unstacked += naive && !in_plan;
        double t0 = now(), c0 = cpu_now();
        SearchResult r = synthesize_complete(spec);
        double dt = now() - t0, dc = cpu_now() - c0;
        t.total_cpu += dc;
        if (dc > t.worst_cpu) t.worst_cpu = dc, t.worst_cpu_seed = seed;
        t.total_seconds += dt;
        if (dt > t.worst_seconds) t.worst_seconds = dt, t.worst_seed = seed;
        ++t.outcomes[outcome_name(r.outcome)];
        if (per_wall)
            std::printf("wall %ld: %s, work %ld, nodes %ld, %.1f ms CPU\n", seed,
                        outcome_name(r.outcome), r.work, r.nodes, 1e3 * dc);
        if (r.found()) {
            t.sag_pillars += r.sag_pillars;
            t.sag_failing_walls += r.sag_failing > 0;
            std::string bad = shelf_check::check(r.shelf);
            if (!bad.empty()) {
                ++t.bad_shelves;
                std::printf("seed %ld: %s\n", seed, bad.c_str());
            }
        } else {
            std::printf("seed %ld: %s: %s\n", seed, outcome_name(r.outcome), r.reason.c_str());
            if (r.outcome == Outcome::Impossible) {
                ++t.constraints[r.constraint];
                t.claims_unproven += !r.proven;
                check_impossibility(spec, r, seed, recheck, t);
            } else {
                ++t.undecided[undecided_kind(r)];
            }
        }
        if ((seed - first + 1) % 100 == 0 && seed - first + 1 < n)
            summary(t, seed - first + 1, first);
    }
    summary(t, n, first);
    return t.bad_shelves || t.proofs_refuted || t.no_plank_unproven || t.claims_unproven ? 1 : 0;
}
