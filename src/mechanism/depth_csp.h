// Depth intervals (thesis 2.1.2.4–5): integer l_i ≤ h_i in [0, 2N] under inclusion (strict),
// layering by overlap (a free layer between) or by hinge (adjacent), and interaction (a shared
// end layer) rules, minimising Σ|I(Pi)| with Gecode branch and bound under a time limit.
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
    double explain_seconds = 1.0;  // infeasible: time for naming a small set of conflicting rules
    bool chassis_includes_all = true;  // the chassis sandwiches every part (2.1.4)
    std::vector<AxleRule> axle_holds;
};

struct DepthLayout {
    std::vector<int> l, h;  // per node
    bool feasible = false;
    bool optimal = false;  // the search finished: the minimum is proven
    bool timed_out = false;
    int total = 0;  // Σ (h_i − l_i + 1) = Σ|I(Pi)|
    long solutions = 0;
    long search_nodes = 0;
    double seconds = 0;
    bool greedy = false;        // the fallback layering (layering_fallback.cpp), not the CSP's
    int lower_bound = 0;        // Σ (2·depth + 1) over the inclusion chains: no layout is smaller
    std::vector<int> conflict;  // infeasible: nodes of a minimal set of contradicting rules
    std::vector<std::string> conflict_rules;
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
