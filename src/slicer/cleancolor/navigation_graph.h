// The sparse navigation graph of one layer (thesis 1.4.4). Nodes sit at integer cells of a grid
// over carriage positions (extruder 0's frame) at `resolution`; several nodes may share a cell.
//  - print nodes: cyclic print paths rasterised (the carriage cells while printing them), only
//    the end points of open paths;
//  - ghost nodes: every cyclic print path seen in the frame of each other extruder;
//  - from the distance field of print+ghost nodes: go-around pathways at `go_around` × nozzle,
//    medial pathways between print paths; and the rampart channel in every extruder's frame.
// Edges (both ways): nodes in neighbouring cells; n → G(d(n)) for the pathway nodes N; n → m for
// m ∈ N with the same closest node and d(n)·d(m) > 0.5. Cost of p → q (thesis form, weights
// per mm, see NavigationParams):
//   Wd·|pq| + Σ_i M_i(q+δ_i)·ao(q+δ_i)·cell + seam_weight·Z(p→q),  M_i over a mismatching colour
// (of this slice or of the one below, where a string would land before being covered),
// Z = visibility of the print-path end of an edge entering or leaving a print path, rampart
// edges 10× cheaper. Long edges sum M over the cells they cross.
#pragma once
#include <functional>
#include <utility>
#include <vector>

#include "core/bitmap.h"
#include "slicer/cleancolor/feature_transform.h"
#include "slicer/cleancolor/seams.h"
#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

struct NavigationParams {
    // planner_resolution, mm. The thesis: 0.05. On our examples 0.2 gives the same ooze within the
    // spread of the planner's choices (bench/clean_color_results.md, session 7) in a third to a
    // fifth of the time: the grid, not the paths, is what a finer cell costs.
    double resolution = 0.2;
    double nozzle = 0.4;   // nozzle width, mm
    double go_around = 4;  // go-around distance in nozzle widths (thesis: 4)
    // Weights in physical units. The thesis uses Wd = 0.1 over the slice extent, Mi = 10 per
    // 0.05 mm node and Z in [0, 1] with ambient occlusion making the part's interior free; with
    // a penalty everywhere those weights make 400 mm detours to save 0.1 mm of ooze, so the
    // defaults here price travel per mm and ooze per mm: 1 mm of ooze ~ 20 mm of detour.
    double wd = 1.0;               // travel cost per mm
    double mismatch = 20;          // per mm of a nozzle over a mismatching colour (× visibility)
    double seam_weight = 100;      // Z factor: a fully visible seam costs 100 mm of travel
    bool seam_relative = true;     // Z less the loop's least (a round loop's seams are free)
    double rampart_discount = 10;  // rampart edges this many times cheaper (thesis: 10)
    // The discount applies to the ooze penalty too (the thesis: the whole edge is cheaper). Off:
    // the nozzle in the rampart is wiped, but the penalty on a rampart edge is the other
    // nozzles', over the part at their offsets, and their ooze is not wiped.
    bool discount_penalty = false;
    double fixed_link_radius = 3.0;  // mm: rampart wall starts link to pathways this close
    double open_link_radius = 5.0;   // mm: open-path ends link straight to others this close
    double loop_link_radius = 30;    // mm: open-path ends link straight to loops this close
    // The ooze penalty counts plastic, not regions: another colour's beads of this layer printed
    // so far (PrintedPenalty, added during the search) and of the layer below where this layer
    // has no bead of the nozzle's own colour; false: the colours' regions (the thesis).
    bool printed_only = true;
    // printed_only: over another colour's bead of this layer not printed yet, this fraction of
    // `mismatch` (a look-ahead: travels after it will cross it), the rest once it is printed.
    double future_weight = 0;
    SeamMode seam = SeamMode::Hidden;
    SeamParams seam_params;
};

struct NavigationInput {
    std::vector<Stroke> strokes;        // the layer's print paths (rampart walls included)
    std::vector<Paths> regions;         // per extruder: colour regions of the slice (world)
    std::vector<Paths> regions_below;   // per extruder, the layer below: ooze lands there too
    std::vector<Stroke> strokes_below;  // the layer below's print paths (NavigationParams::
                                        // printed_only prices its beads, not regions_below)
    std::vector<Vec2> offsets;          // per extruder, offsets[0] = 0
    Paths channel;                      // rampart circulation rings (world), may be empty
    std::function<double(Vec2)> ao;     // visibility in [0, 1] at a world point; empty: 1
};

enum class NodeKind : unsigned char { Print, Ghost, GoAround, Medial, Rampart };

struct NavigationGraph {
    GridFrame frame;          // carriage positions
    std::vector<int> cell;    // per node: j * width + i
    std::vector<int> stroke;  // per node: print path index, -1 for navigation nodes
    std::vector<NodeKind> kind;
    std::vector<int> first;  // CSR: edges of node n are [first[n], first[n+1])
    std::vector<int> target;
    std::vector<float> cost;
    std::vector<std::vector<int>> stroke_nodes;  // per stroke: its print nodes
    std::vector<float> visibility;               // per node: Z weight of print nodes (0..1)
    // printed_only: per cell, bit i: nozzle i over another colour of this slice, left out of
    // `cost` (later_mismatch_bits); per edge: 0 none of its cells has such a bit, 1 some,
    // 2 some and a rampart edge (discounted).
    std::vector<std::uint8_t> later, edge_later;

    int size() const { return int(cell.size()); }
    Vec2 position(int node) const {
        return frame.center(cell[node] % frame.width, cell[node] / frame.width);
    }
};

// Grid-sized buffers reused from one layer to the next (one per thread): no per-layer allocation
// of the dense arrays. `head` is left all -1 between calls.
struct NavigationScratch {
    std::vector<int> head;     // per cell: first node of the cell, -1
    std::vector<SiteXY> near;  // per cell: nearest print/ghost node cell
    std::vector<float> pen;    // per cell: penalty, valid where pen_stamp == generation
    std::vector<std::uint32_t> pen_stamp;
    std::vector<std::uint8_t> mismatches;     // per cell: nozzles over a mismatching colour
    std::vector<std::pair<int, int>> edges;   // the layer's edges as gathered, before the CSR
    std::vector<std::pair<int, int>> groups;  // (site cell, node) of the site-linked nodes
    std::uint32_t generation = 0;
    Bitmap colour, colour_tmp;  // the slice's colour image, one colour rasterised
    // The planner's per-node state (one cache line holds a node's), its arcs (target and cost
    // side by side) and its settle log (travel_planner.cpp).
    struct PlannerNode {
        float dist;
        int pred, settled_at, stroke;
    };
    struct Arc {
        int target;
        float cost;
    };
    std::vector<PlannerNode> node;
    std::vector<Arc> arcs;
    std::vector<int> pred_of, touched, heap_pos;
    std::vector<std::pair<int, int>> log, log_alt;
};

NavigationGraph navigation_graph(const NavigationInput& in, const NavigationParams& params = {},
                                 NavigationScratch* scratch = nullptr);

}  // namespace fab::cleancolor
