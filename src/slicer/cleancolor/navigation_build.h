// The steps of navigation_graph (thesis 1.4.4), in the order it runs them, on one shared state:
// the grid (frame), the sites (print and ghost nodes), the pathways (go-around, medial, rampart
// channel), the penalty grid, the edges, then costs and CSR. Private to navigation_graph*.cpp.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "slicer/cleancolor/navigation_graph.h"

namespace fab::cleancolor {

// Nodes with a list of the nodes of each cell (head per cell, linked through next).
struct GraphNodes {
    NavigationGraph& g;
    std::vector<int>& head;  // first node per cell (linked lists through next)
    std::vector<int> next;
    std::vector<char> rampart;

    int add(int cell, int stroke, NodeKind kind);
};

constexpr long kFarSite = 1L << 40;       // squared distance of a cell without a site
constexpr std::uint8_t kLaterBit = 0x80;  // in a dense count byte: some later mismatch

struct GraphBuild {
    GraphBuild(const NavigationInput& in, const NavigationParams& p, NavigationScratch& sc,
               NavigationGraph& g);

    const NavigationInput& in;
    const NavigationParams& p;
    NavigationScratch& sc;
    NavigationGraph& g;
    GraphNodes bl;
    std::vector<Vec2> off;  // per extruder, at least one
    int ne = 1;
    double res = 0, radius_px = 0;  // radius_px: the go-around distance in cells
    int w = 0, h = 0;
    int sites_end = 0;            // nodes [0, sites_end) are the sites
    std::vector<char> open_node;  // per site: an end of an open path
    // Penalty grid: dense (counts per cell) or lazy (pen_at); the colour image's shift per
    // nozzle; the penalty of each count byte.
    bool dense = false;
    std::vector<int> shift_i, shift_j;
    float pen_of_count[256] = {0};

    int ext(const Stroke& s) const;
    int cell_of(int i, int j) const { return j * w + i; }
    long dist2(int i, int j) const;  // squared cells to the closest site, kFarSite: none
    int site_cell(int c) const;      // the closest site's cell, -1: none
    bool open_end(int cell) const;   // some site of the cell ends an open path
    double weight_over(unsigned c, unsigned own) const;
    float pen_at(int i, int j);  // penalty of carriage cell (i, j)
};

bool graph_frame(GraphBuild& b);   // the carriage grid; false: nothing to plan
void add_sites(GraphBuild& b);     // print and ghost nodes
void add_pathways(GraphBuild& b);  // go-around, medial and rampart channel nodes
void penalty_grid(GraphBuild& b);
void gather_edges(GraphBuild& b, std::vector<std::pair<int, int>>& edges);
void relative_seams(GraphBuild& b);
// (cost, later kind: 0 none of its cells has a later bit, 1 some, 2 some and a rampart edge)
std::pair<float, std::uint8_t> edge_cost(GraphBuild& b, int from, int to);

}  // namespace fab::cleancolor
