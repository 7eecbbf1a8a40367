// The snapping operation (thesis 3.3.2): snaps an end ("edge") of a horizontal plank onto another
// horizontal plank or onto the ground, growing planks and adding vertical planks as needed.
//  - Vertical: the edge is above the target; a vertical plank stands on the target under the
//    edge. Parallel planks (Fig. 3.5) are aligned as seen from above; perpendicular ones (Fig. 3.6)
//    put the vertical across the target's width, extending the edge over the target (up to its
//    far face) so the vertical stands fully on it.
//  - Merge: same level, parallel and aligned: the plank grows over the gap and absorbs the other.
//  - Butt: same level, perpendicular: the plank grows until its end touches the other's side.
//  - Pillar (Snapping(E, Ground)): a vertical plank from the floor to the edge.
// Cost = wood added (mm of plank). Collisions with items, avoid zones and planks are resolved by
// extending along the edge (Fig. 3.7) or the operation is refused with infinite cost (Fig. 3.8).
// Every connection becomes a Joint; connection_constraints() gives the linear equalities that
// keep it during editing (3.2.2).
#pragma once
#include <limits>
#include <vector>

#include "shelf/plank.h"

namespace fab::shelf {

struct SnapParams {
    double min_vertical = 20;      // mm, shortest vertical plank between two levels
    double max_extension = 600;    // mm, how far a plank may grow to clear an obstacle
    double align_tolerance = 0.5;  // mm, planks closer than this are aligned
    double max_overhang = 250;     // mm a plank end may stick out past the vertical under it
    double overhang_penalty = 1;   // cost per mm of overhang (so flush ends win at equal wood)
    double min_bridge = 50;        // mm, shortest bridge (FeasibilityParams::min_horizontal)
};

enum class SnapKind { None, Vertical, Merge, Butt, Pillar, Bridge };

struct Edge {
    int plank = -1;
    int side = 0;  // +1: the end at max along the length axis, -1: at min
    bool operator==(const Edge&) const = default;
};

struct SnapOp {
    SnapKind kind = SnapKind::None;
    Edge edge;
    int target = -1;  // the other horizontal plank (-1: ground)
    double cost = std::numeric_limits<double>::infinity();
    Plank new_a, new_b;   // the edge's plank and the target after the operation
    Plank vertical;       // the added vertical plank (Vertical, Pillar)
    double overhang = 0;  // how far the plank end sticks out past the vertical
    int carried = -1;     // a vertical under the target's end that moves with the grown end
    Plank carried_to;
    bool flush = false;  // the vertical is flush with a face of the target
    int flush_axis = 0, flush_side = 0;
    Plank bridge;  // Bridge: the new horizontal plank the vertical stands on
    bool valid() const { return kind != SnapKind::None; }
};

// Ends of horizontal planks not yet connected (no Rest or Butt joint).
std::vector<Edge> free_edges(const Shelf& s);
bool edge_supported(const Shelf& s, Edge e);
// True when `b` lies within the room (above the floor when there is none) and clear of every
// item, avoid zone and plank other than skip_a and skip_b.
bool clear_of_all(const Shelf& s, const Box& b, int skip_a = -1, int skip_b = -1);

// The cheapest way to snap `e` onto plank `target` / onto the ground (invalid when impossible).
SnapOp snap_to_plank(const Shelf& s, Edge e, int target, const SnapParams& p = {});
SnapOp snap_to_ground(const Shelf& s, Edge e, const SnapParams& p = {});

// Beyond the thesis, for the complete search only (the greedy never bridges): when the column
// under the end runs into an item (or a zone, or a plank it cannot stand on), a new horizontal
// plank with nothing on it is laid just above that obstacle, past it by a plank thickness at each
// end, and the vertical stands on it; the new plank's two ends are then held like any other.
// snap_bridges gives every variant, cheapest first: the vertical at the end or, within
// max_overhang, nearest to either edge of the obstacle; the bridge past the obstacle on both
// sides or on one side only (its end over the obstacle then held by a vertical beside it, and a
// bridge against the room's wall still fits). snap_bridge is the cheapest of them.
SnapOp snap_bridge(const Shelf& s, Edge e, const SnapParams& p = {});
std::vector<SnapOp> snap_bridges(const Shelf& s, Edge e, const SnapParams& p = {});

// Applies the operation: resizes planks, adds the vertical plank and joints (a merge removes the
// absorbed plank and renumbers).
void apply_snap(Shelf& s, const SnapOp& op);

// Linear equalities that keep a joint / an item resting on its plank.
std::vector<LinearConstraint> connection_constraints(const Shelf& s, const Joint& j);
// All constraints of the shelf: item rests plus every joint's.
std::vector<LinearConstraint> shelf_constraints(const Shelf& s);

// Extent of a plank along an axis.
inline double lo(const Plank& p, const PlankStock& st, int axis) {
    return plank_box(p, st).min[axis];
}
inline double hi(const Plank& p, const PlankStock& st, int axis) {
    return plank_box(p, st).max[axis];
}

}  // namespace fab::shelf
