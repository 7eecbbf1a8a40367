// The complete search around Algorithm 10 (thesis 3.3.1): when the greedy choice of the cheapest
// snapping paints itself into a corner, backtrack over the operations. The search space is the
// snapping model of 3.3.2 plus bridges (snap_bridge): every end of every horizontal plank held by
// a vertical plank (onto a plank below, a bridge or the floor), a merge or a butt joint, at the
// positions the snapping considers, with planks grown at most SnapParams::max_extension and ends
// overhanging at most max_overhang, all within the stock length, clear of items, avoid zones,
// other planks and the room's walls.
// Phase 1 branches on the end with the fewest operations left; phase 2 on every (end, operation)
// pair (an end can become holdable only after another end's operation); both give a state up as
// soon as one end has no operation left, and never revisit a state that failed. That pruning is
// not sound (an end may become holdable after another end's operation), so an exhausted search
// proves nothing: impossibility is claimed only when the exact model of support_proof.h proves
// an end unholdable, checked before anything else. An exhausted search is retried with planks
// flush with their items, then reported Undecided with the plank it got stuck at and the class
// of constraints whose lifting gives a shelf. When both phases run out of budget, a few restarts
// in seeded random order; everything within SearchParams::work_limit.
#pragma once
#include <string>
#include <vector>

#include "shelf/spec.h"
#include "shelf/synthesis.h"

namespace fab::shelf {

enum class Outcome {
    Greedy,       // Algorithm 10 alone
    Backtracked,  // found by the backtracking
    Built,        // built from the grounding table of support_proof.h (build_from_grounding)
    Impossible,   // proven (support_proof.h, or no plank fits under an item): no shelf exists
    Undecided,    // neither: the budget ran out, or the pruned search ran out (see exhausted)
};
const char* outcome_name(Outcome o);

struct SearchParams {
    SynthesisParams synthesis;
    long node_limit = 2000;  // snapping operations each phase of the backtracking may apply
    // Branch on every (end, operation) pair at each step instead of the operations of the most
    // constrained end only: slower, used to check claimed impossibilities.
    bool all_branches = false;
    // Fail a state as soon as one end has no operation left. Sound only if no later operation
    // could make that end holdable (a plank grown or bridged under it), which is not guaranteed:
    // the exact check of bench/shelf_sweep_bench.cpp turns it off.
    bool prune_dead_ends = true;
    bool explain = true;  // when stuck, find the constraint class whose lifting gives a shelf
    // Try the exact model (support_proof.h) first; off only to test it against found shelves.
    bool prove = true;
    bool props = true;  // verticals under spans that sag past the material's limit (sag.h)
    int restarts = 4;   // when both phases run out: restarts in random order, node_limit / 4 each
    // Bound on the whole call (phases, restarts, builder, explanation) in work: snap evaluations
    // (one free end against one target plank; the builder's tables by their size). The same wall
    // stops at the same point on every run and machine. 0: none. The default keeps 20 items
    // under 1 s of CPU (bench/results-shelf.md: the builder's work costs more CPU than the
    // backtracking's, 1 000 000 gave 0.99 s on seed 1973 once the builder got a second pass).
    long work_limit = 900'000;
    long first_work = 120'000;  // of it, at most this for the backtracking on one end
    long build_work = 700'000;  // and this for build_from_grounding
    // Optional bound in CPU seconds of the calling thread (0: none, the default). Where it bites,
    // reruns may differ.
    double seconds = 0;
};

struct SearchResult {
    Outcome outcome = Outcome::Undecided;
    Shelf shelf;             // when found
    long nodes = 0;          // operations applied by the backtracking
    long work = 0;           // of SearchParams::work_limit, spent
    long unstable = 0;       // shelves it completed that make_stable could not make stand
    std::string reason;      // impossible / undecided: one sentence naming items and constraint
    std::string constraint;  // "items", "avoid zones", "room walls", "stock length", "reach"
    // The work budget (or SearchParams::seconds) ran out: Undecided, or an unnamed constraint.
    bool out_of_time = false;
    // Exhausted over every order of the operations, not only one end at a time (the most
    // constrained end first, which can miss an end made holdable by a later operation).
    bool every_order = false;
    // Undecided with the operations run out rather than the budget: the search, which gives a
    // state up as soon as one end has no operation left, found nothing; no proof either.
    bool exhausted = false;
    // Impossible by the exact model of support_proof.h: an end no shelf of the model can hold
    // (otherwise an impossibility is the exhausted search's claim only).
    bool proven = false;
    std::vector<std::string> stuck_items;  // the items whose plank could not be held
    int sag_pillars = 0;                   // verticals added under sagging spans
    int sag_failing = 0;                   // spans still past the limit (no clear column)
    bool found() const {
        return outcome == Outcome::Greedy || outcome == Outcome::Backtracked ||
               outcome == Outcome::Built;
    }
};

// Greedy first, then backtracking; the shelf found is stable (make_stable, then props under the
// groups that still do not stand: floor_props.h, their work in the budget) with every end held,
// and then propped where a span sags past the limit (add_sag_pillars).
SearchResult synthesize_complete(const Spec& spec, const SearchParams& p = {});

// The same spec without one class of constraints ("avoid zones", "room walls", "stock length",
// "reach"): what the explanation relaxes.
Spec relaxed(const Spec& spec, const std::string& constraint, SynthesisParams& synthesis);

}  // namespace fab::shelf
