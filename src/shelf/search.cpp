#include "shelf/search.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <memory>
#include <random>
#include <unordered_set>

#include "core/error.h"
#include "shelf/feasibility.h"
#include "shelf/floor_props.h"
#include "shelf/sag.h"
#include "shelf/support_proof.h"

namespace fab::shelf {
namespace {

// The calling thread's CPU time: the bound is on the search's own work, not on what other
// processes of a shared machine take from it (wall time follows on an idle machine).
struct Clock {
    using duration = std::chrono::nanoseconds;
    using rep = duration::rep;
    using period = duration::period;
    using time_point = std::chrono::time_point<Clock>;
    static constexpr bool is_steady = true;
    static time_point now() {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return time_point(duration(rep(ts.tv_sec) * 1000000000 + ts.tv_nsec));
    }
};

// What bounds a call: the work it may do, counted in snap evaluations (one free end against one
// target plank, about 0.6-1 us of CPU; a grounding table of the builder by its size), so that
// every run of a wall ends at the same point of the search and decides the same; and optionally
// CPU time (SearchParams::seconds, off by default). Sub-bounds share the count of the whole call.
struct Bound {
    // A table of `size` (mm of height times obstacles) takes about 0.2 ms + 4.5 ns x size
    // (measured on seeds 8, 12, 17, 22, 24, 26, 30 and 39).
    static long table_work(long size) { return 250 + size / 180; }
    Clock::time_point deadline = Clock::time_point::max();
    long work_end = LONG_MAX;  // on the shared count
    std::shared_ptr<long> used = std::make_shared<long>(0);

    static Bound of(const SearchParams& p) {
        Bound b;
        if (p.seconds > 0)
            b.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(p.seconds));
        if (p.work_limit > 0) b.work_end = p.work_limit;
        return b;
    }
    bool over() const { return *used >= work_end || Clock::now() > deadline; }
    bool timed_out() const { return Clock::now() > deadline; }
    long left() const { return std::max(0L, work_end - *used); }
    // The same bound, ending `work` from now at the latest.
    Bound at_most(long work) const {
        Bound b = *this;
        b.work_end = std::min(work_end, *used + work);
        return b;
    }
    // What is left of it as the bounds of a separate call.
    void hand_over(SearchParams& q) const {
        q.work_limit = work_end == LONG_MAX ? 0 : std::max(1L, left());
        q.seconds =
            deadline == Clock::time_point::max()
                ? 0
                : std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
    }
};

// FNV-1a over the geometry and topology, rounded to 1e-6 mm: two paths that reach the same
// shelf meet in the memo of failed states.
std::uint64_t state_hash(const Shelf& s) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](std::int64_t v) {
        for (int k = 0; k < 8; ++k)
            h = (h ^ ((std::uint64_t(v) >> (8 * k)) & 0xff)) * 1099511628211ull;
    };
    auto mixd = [&](double v) { mix(std::llround(v * 1e6)); };
    for (const Plank& p : s.planks) {
        mix(int(p.orientation) * 2 + p.width_axis);
        for (int k = 0; k < 3; ++k) mixd(p.center[k]);
        mixd(p.length);
    }
    for (const Joint& j : s.joints)
        mix((j.upper * 4096LL + j.lower) * 8 + int(j.kind) * 2 + (j.side > 0));
    for (int q : s.item_plank) mix(q);
    return h;
}

std::vector<SnapOp> operations_of(const Shelf& s, Edge e, const SnapParams& p) {
    std::vector<SnapOp> ops = edge_operations(s, e, p);
    std::stable_sort(ops.begin(), ops.end(),
                     [](const SnapOp& a, const SnapOp& b) { return a.cost < b.cost; });
    // The last resort: a bridge adds a plank with two ends to hold.
    for (SnapOp& br : snap_bridges(s, e, p)) ops.push_back(std::move(br));
    return ops;
}

// Depth-first search over snapping operations with a memo of states whose subtree failed.
struct Backtracker {
    Backtracker(const SearchParams& params, Bound b, std::mt19937_64* shuffle = nullptr)
        : p(params), bound(std::move(b)), rng(shuffle) {}
    const SearchParams& p;
    Bound bound;
    std::mt19937_64* rng;          // restarts: operations in random order
    long nodes = 0, unstable = 0;  // operations applied, complete shelves that would not stand
    bool budget_out = false, out_of_time = false;
    std::unordered_set<std::uint64_t> failed;
    std::string stuck;  // the items of the dead end met nearest the root
    int stuck_depth = INT_MAX;
    Shelf result;

    bool finish(Shelf s) {
        make_stable(s, p.synthesis);
        // Every end may already rest on a vertical (the builder's shelves): props then.
        if (!check_stability(s, p.synthesis.stability).stable)
            prop_weak_groups(s, p.synthesis.stability, bound.left(), bound.used.get());
        if (!check_stability(s, p.synthesis.stability).stable) {
            ++unstable;
            return false;
        }
        for (size_t i = 0; i < s.planks.size(); ++i) s.planks[i].id = int(i);
        s.constraints = shelf_constraints(s);
        if (!assess(s).feasible) {
            ++unstable;
            return false;
        }
        result = std::move(s);
        return true;
    }

    // The operations to branch on; empty with `stuck` noted when some end cannot be held.
    std::vector<SnapOp> branches(const Shelf& s, const std::vector<Edge>& edges, int depth) {
        std::vector<std::vector<SnapOp>> per;
        size_t best = 0;
        *bound.used += long(edges.size()) * long(s.planks.size() + 1);
        auto done = [&] { return per.empty() ? std::vector<SnapOp>{} : per[best]; };
        for (Edge e : edges) {
            per.push_back(operations_of(s, e, p.synthesis.snap));
            if (per.back().empty()) {
                if (depth < stuck_depth) stuck_depth = depth, stuck = item_names(s, e.plank);
                if (p.prune_dead_ends) return {};
                per.pop_back();
                continue;
            }
            if (per.back().size() < per[best].size()) best = per.size() - 1;
        }
        if (!p.all_branches) {
            std::vector<SnapOp> ops = done();
            if (rng)  // Fisher-Yates on the generator's raw output (same on every platform)
                for (size_t i = ops.size(); i > 1; --i)
                    std::swap(ops[i - 1], ops[size_t(uniform01(*rng) * double(i))]);
            return ops;
        }
        std::vector<SnapOp> all;
        for (auto& v : per) all.insert(all.end(), v.begin(), v.end());
        std::stable_sort(all.begin(), all.end(),
                         [](const SnapOp& a, const SnapOp& b) { return a.cost < b.cost; });
        return all;
    }

    bool run(const Shelf& s, int depth) {
        std::vector<Edge> edges = free_edges(s);
        if (edges.empty()) return finish(s);
        for (const SnapOp& op : branches(s, edges, depth)) {
            if (nodes >= p.node_limit || bound.over()) {
                out_of_time = nodes < p.node_limit;
                budget_out = true;
                return false;
            }
            ++nodes;
            Shelf c = s;
            apply_snap(c, op);
            std::uint64_t h = state_hash(c);
            if (failed.count(h)) continue;
            if (run(c, depth + 1)) return true;
            if (budget_out) return false;
            failed.insert(h);
        }
        return false;
    }
};

std::string constraint_of(const std::string& blocker_message) {
    if (blocker_message.find("avoid zone") != std::string::npos) return "avoid zones";
    if (blocker_message.find("room's walls") != std::string::npos) return "room walls";
    return "items";
}

const char* phrase(const std::string& constraint) {
    if (constraint == "avoid zones") return "the avoid zones";
    if (constraint == "room walls") return "the room's walls";
    if (constraint == "stock length") return "the stock length";
    return "the reach of a snapping (planks grown at most max_extension, ends overhanging at "
           "most max_overhang)";
}

// Which class of constraints, lifted alone, lets a shelf exist ("items" when none does, "" when
// the time ran out first).
std::string responsible(const Spec& spec, const SearchParams& p, const Bound& bound) {
    for (const char* c : {"avoid zones", "room walls", "stock length", "reach"}) {
        if (std::strcmp(c, "avoid zones") == 0 && spec.avoid.empty()) continue;
        if (std::strcmp(c, "room walls") == 0 && !spec.has_room) continue;
        if (bound.over()) return "";
        SearchParams q = p;
        q.explain = false;
        q.props = false;
        q.node_limit = std::min(p.node_limit, 300L);
        bound.hand_over(q);
        Spec r = relaxed(spec, c, q.synthesis);
        SearchResult lifted = synthesize_complete(r, q);
        *bound.used += lifted.work;
        if (lifted.found()) return c;
        if (lifted.out_of_time) return "";
    }
    return "items";
}

// The pruned search ran out of operations without a shelf: names the plank it got stuck at and
// which class of constraints, lifted, gives a shelf. Not a claim that none exists (only
// support_proof.h proves that).
void explain(const Spec& spec, const SearchParams& p, const Bound& bound, const std::string& stuck,
             SearchResult& r) {
    r.stuck_items = {stuck};
    r.constraint = p.explain ? responsible(spec, p, bound) : "";
    if (p.explain && r.constraint.empty()) r.out_of_time = true;
    r.reason = "no shelf found, and none proven impossible: the search (" +
               std::string(r.every_order ? "every order of the operations" : "one end at a time") +
               ") got stuck at the plank of " + stuck + "; ";
    if (r.constraint == "items")
        r.reason +=
            "without the avoid zones, the room's walls, the stock length or the reach limits it "
            "found none either";
    else if (r.constraint.empty())
        r.reason += "its budget ran out before trying without the avoid zones, walls or limits";
    else
        r.reason += std::string("without ") + phrase(r.constraint) + " a shelf exists";
}

}  // namespace

const char* outcome_name(Outcome o) {
    switch (o) {
        case Outcome::Greedy:
            return "greedy";
        case Outcome::Backtracked:
            return "backtracked";
        case Outcome::Built:
            return "built from the table";
        case Outcome::Impossible:
            return "impossible";
        case Outcome::Undecided:
            return "undecided";
    }
    return "?";
}

Spec relaxed(const Spec& spec, const std::string& constraint, SynthesisParams& synthesis) {
    Spec r = spec;
    if (constraint == "avoid zones") r.avoid.clear();
    if (constraint == "room walls") r.has_room = false;
    if (constraint == "stock length") r.stock.length = 1e5;
    if (constraint == "reach") {
        synthesis.snap.max_extension = std::max(synthesis.snap.max_extension, r.stock.length);
        synthesis.snap.max_overhang = std::max(synthesis.snap.max_overhang, r.stock.length / 2);
    }
    return r;
}

namespace {

// The answers that need no search: the exact model's proof, or Algorithm 10's greedy shelf.
bool decided_without_search(const Spec& spec, const SearchParams& p, const Shelf& start,
                            SearchResult& r) {
    SupportProof proof;
    if (p.prove) proof = prove_unsupportable(start, p.synthesis.snap);
    if (proof.proven) {
        r.outcome = Outcome::Impossible;
        r.proven = r.every_order = true;
        r.reason = proof.reason;
        r.constraint = proof.constraint;
        r.stuck_items = {proof.items};
        return true;
    }
    if (!p.all_branches) try {
            Shelf g = synthesize(spec, p.synthesis);
            if (check_stability(g, p.synthesis.stability).stable) {
                r.outcome = Outcome::Greedy;
                r.shelf = std::move(g);
                return true;
            }
        } catch (const InputError&) {
        }
    return false;
}

// Branching on one end misses orders where an end becomes holdable only after another end's
// operation (a plank grown under it): every order before claiming anything; then, both out of
// budget, a few restarts in random order (heavy-tailed searches often end quickly from another
// first choice). `bt` is the one-end search that failed; it collects what they found.
bool search_every_order(const Shelf& start, const SearchParams& p, const Bound& bound,
                        Backtracker& bt, SearchResult& r) {
    bool ok = false;
    if (!p.all_branches) {
        SearchParams q = p;
        q.all_branches = true;
        Backtracker all(q, bound);
        ok = all.run(start, 0);
        r.nodes += all.nodes;
        r.unstable += all.unstable;
        bt.out_of_time = bt.out_of_time || all.out_of_time;
        if (ok) bt.result = std::move(all.result);
        r.every_order = !ok && !all.budget_out;
        // One end at a time exhausted, every order out of budget: still a claim, a weaker one.
        bt.budget_out = bt.budget_out && all.budget_out;
        if (bt.stuck.empty()) bt.stuck = all.stuck;
    } else {
        r.every_order = !bt.budget_out;
    }
    for (int k = 0; !ok && bt.budget_out && k < p.restarts; ++k) {
        SearchParams q = p;
        q.node_limit = p.node_limit / 4;
        std::mt19937_64 g(std::uint64_t(k) + 1);
        Backtracker rb(q, bound, &g);
        ok = rb.run(start, 0);
        r.nodes += rb.nodes;
        bt.out_of_time = bt.out_of_time || rb.out_of_time;
        if (ok) bt.result = std::move(rb.result);
    }
    return ok;
}

// No shelf and no proof: why, as far as the search can tell.
// (The pruned search's dead end is explained once both margins have been tried.)
void state_undecided(const Backtracker& bt, SearchResult& r) {
    r.outcome = Outcome::Undecided;
    if (bt.budget_out) {
        r.out_of_time = bt.out_of_time;
        r.reason = "the search stopped after " + std::to_string(r.nodes) + " snapping operations" +
                   (bt.out_of_time ? " (its work budget)" : "") +
                   " without a shelf or a proof that none exists";
        return;
    }
    r.exhausted = true;
    if (bt.stuck.empty()) {
        r.constraint = "stability";
        r.reason =
            "no shelf found, and none proven impossible: every way the search held all plank "
            "ends left a group of planks that cannot be made to stand";
    } else {
        r.stuck_items = {bt.stuck};
        r.reason =
            "no shelf found, and none proven impossible: the search got stuck at the plank of " +
            bt.stuck;
    }
}

// `order_share`: of the budget left after the builder, the share of the search over every order.
SearchResult search(const Spec& spec, const SearchParams& p, const Bound& bound,
                    double order_share) {
    SearchResult r;
    if (bound.over()) {
        r.out_of_time = true;
        r.reason = "the search's budget ran out before it started";
        return r;
    }
    Shelf start;
    try {
        start = initial_shelf(spec, p.synthesis);
    } catch (const InputError& e) {
        if (p.synthesis.end_margin > 0) {  // planks flush with their items fit closer together
            SearchParams q = p;
            q.synthesis.end_margin = 0;
            return search(spec, q, bound, 1);
        }
        r.outcome = Outcome::Impossible;
        r.proven = true;  // initial_shelf tries every position across the width, both ways
        r.reason = std::string("no shelf exists: ") + e.what();
        r.constraint = constraint_of(e.what());
        return r;
    }
    if (decided_without_search(spec, p, start, r)) return r;
    // The backtracking on one end at a time first: where it finds a shelf, that shelf is the
    // lighter one (the table's gives every plank end its own vertical); it finds most within a
    // few ten thousand of work. Then the table's builder, and what is left for every order.
    const bool can_build = p.prove && !p.all_branches;
    Backtracker bt(p, can_build ? bound.at_most(p.first_work) : bound);
    bool ok = bt.run(start, 0);
    r.nodes = bt.nodes;
    r.unstable = bt.unstable;
    if (!ok && can_build) {
        Shelf built;
        Backtracker check(p, bound);
        const Bound building = bound.at_most(p.build_work);
        auto stop = [&](long size) {
            *building.used += Bound::table_work(size);
            return building.over();
        };
        auto accept = [&](const Shelf& b) { return check.finish(b); };
        if (build_from_grounding(start, p.synthesis.snap, built, stop, accept)) {
            r.outcome = Outcome::Built;
            r.shelf = std::move(check.result);
            return r;
        }
    }
    if (!ok)
        ok = search_every_order(start, p, bound.at_most(long(double(bound.left()) * order_share)),
                                bt, r);
    if (ok) {
        r.outcome = Outcome::Backtracked;
        r.shelf = std::move(bt.result);
    } else {
        state_undecided(bt, r);
    }
    return r;
}

// Props the spans that sag past the material's limit; the extra verticals only widen the floor
// contacts or join groups that stood alone, so the shelf stays stable.
void reinforce(SearchResult& r) {
    r.sag_pillars = prop_sagging_spans(r.shelf, &r.sag_failing);
}

// The planks start with end_margin of wood beyond their items; an end that must hold a vertical
// just short of an obstacle may then overhang too far, so a failed search is tried again with the
// planks flush with their items before anything is claimed.
SearchResult search_both_margins(const Spec& spec, const SearchParams& p, const Bound& bound) {
    const bool flush_next = p.synthesis.end_margin > 0;
    SearchResult r = search(spec, p, bound, flush_next ? 0.5 : 1);
    if (r.found() || r.proven || !flush_next) return r;
    if (bound.over()) {  // no budget left to try flush planks
        r.out_of_time = true;
        return r;
    }
    SearchParams q = p;
    q.synthesis.end_margin = 0;
    SearchResult flush = search(spec, q, bound, 1);
    if (flush.found() || flush.proven) return flush;
    flush.nodes += r.nodes;
    flush.exhausted = flush.exhausted && r.exhausted;
    return flush;
}

}  // namespace

SearchResult synthesize_complete(const Spec& spec, const SearchParams& p) {
    const Bound bound = Bound::of(p);
    SearchResult r = search_both_margins(spec, p, bound);
    if (r.outcome == Outcome::Undecided && r.exhausted && !r.stuck_items.empty())
        explain(spec, p, bound, r.stuck_items.front(), r);
    r.work = *bound.used;
    if (r.found() && p.props) reinforce(r);
    return r;
}

}  // namespace fab::shelf
