// Generating inclusions (thesis 2.1.2.3): orient the H and O edges of the mechanism graph so that
// an edge a → b means I(a) ⊃ I(b). Chassis edges first, then H, then O, constrained edges first
// in each; an orientation must respect erasing/detachment constraints, never put an inclusion
// path between interacting parts, never close a cycle and never give two layered parts a common
// descendant. When no orientation is possible the edge becomes a layering rule and the
// orientation restarts. Free choices take the orientation of smallest longest-path cost.
#pragma once
#include <string>
#include <vector>

#include "mechanism/analysis.h"

namespace fab::mechanism {

struct Inclusion {
    int outer = 0, inner = 0;  // I(outer) ⊃ I(inner)
    EdgeKind kind = EdgeKind::O;
};

struct Layering {
    int a = 0, b = 0;
    EdgeKind kind = EdgeKind::O;  // H: adjacent intervals; O: at least one free layer between
};

struct LayoutGraph {
    int nodes = 0;
    int chassis = -1;
    std::vector<Inclusion> inclusions;
    std::vector<Layering> layerings;
    std::vector<std::pair<int, int>> interactions;  // C edges
    int restarts = 0;
    std::vector<std::string> log;  // one line per contradiction, for the report
};

LayoutGraph orient_graph(const Analysis& analysis);

// Longest path (in edges) from `node` along inclusions; used by the cost heuristic.
int longest_path(const std::vector<std::vector<int>>& children, int node);

}  // namespace fab::mechanism
