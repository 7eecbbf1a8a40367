// Depth intervals (thesis 2.1.2.4–5): integer l_i ≤ h_i under inclusion (strict), layering by
// overlap (a free layer between) or by hinge (adjacent), and interaction (a shared end layer)
// rules, minimising Σ|I(Pi)|. The thesis ran Minion for up to 90 s on the whole problem; here an
// answer always comes back within the time limit:
//  - the parts split into components that share no rule (the chassis, which includes every
//    part, is placed around them afterwards), each solved on its own, smallest first;
//  - the mirror image of a layout is a layout: one part is kept in the lower half;
//  - the first solution of a depth-first descent (outer parts first, thinnest and lowest first:
//    a greedy layering that keeps the inclusions) starts a branch and bound; if that does not
//    finish within its share of the work, large neighbourhood search frees a connected set of
//    parts around a random one, keeps the rest, and looks for a better layout of the freed ones;
//  - with a chassis, Σ|I| also counts the chassis, as tall as the tallest component: capping the
//    tallest components' height trades their thickness for the chassis'.
//  - a component with no layout (thesis Fig. 2.6), or none found in time, falls back to one layer
//    per part (greedy_layering) while the others keep their inclusions.
// The work is bounded by search failures (the same answer on every run) and by the time limit.
#pragma once
#include <string>
#include <vector>

#include "mechanism/layout_graph.h"

namespace fab::mechanism {

// A part held by the chassis through an axle that other parts sweep over (crankshaft.h): the layer
// just below or just above the part must be free of those coverers, so the chassis can reach it.
struct AxleRule {
    int node = -1;
    std::vector<int> coverers;
};

struct CspParams {
    double seconds = 30.0;         // time limit; the best solution found is returned
    long fails = 200000;           // work limit (search failures), so reruns agree
    double explain_seconds = 1.0;  // infeasible: time for naming a small set of conflicting rules
    bool chassis_includes_all = true;  // the chassis sandwiches every part (2.1.4)
    std::vector<AxleRule> axle_holds;
    bool split_components = true;  // false: one model of every part and the chassis (tests)
    unsigned seed = 1;             // neighbourhoods of the large neighbourhood search
};

struct DepthLayout {
    std::vector<int> l, h;     // per node
    bool feasible = false;     // l and h hold a layout
    bool keeps_rules = false;  // ... that keeps every rule (no component fell back)
    bool optimal = false;      // the search finished: the minimum is proven
    bool timed_out = false;
    int total = 0;  // Σ (h_i − l_i + 1) = Σ|I(Pi)|
    long solutions = 0;
    long search_nodes = 0;
    double seconds = 0;
    bool greedy = false;  // some part's layout is the fallback layering, not the CSP's
    int lower_bound = 0;  // no layout is smaller (the optimum when optimal)
    int components = 0;   // independent components solved
    int fallback_components = 0;
    long improvements = 0;             // better layouts found by large neighbourhood search
    std::vector<std::string> dropped;  // contacts the fallback could not keep on a shared layer
    std::vector<int> conflict;         // infeasible: nodes of a minimal set of contradicting rules
    std::vector<std::string> conflict_rules;
    // "optimal", "best found" (gap total − lower_bound), "fallback" (some component layered) or
    // "one layer per part" (greedy_layering's, taken by the pipeline).
    std::string status() const;
};

// A layout that always exists: each part on one layer, the chassis around them all (layering
// instead of inclusion; thesis 2.1.2.5). `dropped` gets the contacts it could not keep on a
// shared layer.
DepthLayout greedy_layering(const LayoutGraph& graph, const std::vector<std::string>& names,
                            std::vector<std::string>& dropped);
int interval_lower_bound(const LayoutGraph& graph);

DepthLayout solve_depths(const LayoutGraph& graph, const std::vector<std::string>& names,
                         const CspParams& params = {});

}  // namespace fab::mechanism
