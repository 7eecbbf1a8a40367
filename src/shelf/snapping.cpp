// Snapping operations of thesis 3.3.2 (Figs. 3.5-3.8) and the constraints they emit (3.2.2).
#include "shelf/snapping.h"

#include <algorithm>
#include <cmath>

namespace fab::shelf {
namespace {

constexpr double kTol = 1e-6;

double end_coord(const Plank& p, int side) {
    return p.center[p.length_axis()] + side * p.length / 2;
}

void set_extent(Plank& p, double lo_v, double hi_v) {
    p.center[p.length_axis()] = (lo_v + hi_v) / 2;
    p.length = hi_v - lo_v;
}

// Grows a horizontal plank so that its end `side` is at `t` (t beyond the current end).
Plank extended_to(Plank p, int side, double t) {
    double a = end_coord(p, -side);
    if (side > 0)
        set_extent(p, a, t);
    else
        set_extent(p, t, a);
    return p;
}

// Grows a horizontal plank along its length axis to contain [lo_v, hi_v].
Plank grown_to_contain(Plank p, double lo_v, double hi_v) {
    double a = std::min(end_coord(p, -1), lo_v), b = std::max(end_coord(p, +1), hi_v);
    set_extent(p, a, b);
    return p;
}

bool inside_room(const Shelf& s, const Box& b) {
    if (!s.has_room) return b.min.z >= -kTol;
    for (int k = 0; k < 3; ++k)
        if (b.min[k] < s.room.min[k] - kTol || b.max[k] > s.room.max[k] + kTol) return false;
    return true;
}

bool has_joints(const Shelf& s, int plank) {
    for (const Joint& j : s.joints)
        if (j.upper == plank || j.lower == plank) return true;
    return false;
}

// The end `side` of horizontal plank `i` may grow: nothing is attached to it.
bool can_extend(const Shelf& s, int i, int side) {
    const Plank& p = s.planks[i];
    for (const Joint& j : s.joints) {
        if ((j.kind == JointKind::Rest || j.kind == JointKind::Butt) && j.upper == i &&
            j.side == side)
            return false;
        if (j.kind == JointKind::Stand && j.lower == i && j.flush &&
            j.flush_axis == p.length_axis() && j.flush_side == side)
            return false;
    }
    return true;
}

// The end `side` of plank i may grow by carrying the vertical under it along (Fig. 3.7 "extends
// both planks"): the vertical is a pillar or stands on a plank that still holds it after the move,
// and nothing else is attached to that end. Returns the vertical's index and where it goes.
bool carry_support(const Shelf& s, int i, int side, double grow, int& index, Plank& moved) {
    const Plank& p = s.planks[i];
    int ax = p.length_axis();
    index = -1;
    for (const Joint& j : s.joints) {
        if (j.kind == JointKind::Butt && j.upper == i && j.side == side) return false;
        if (j.kind == JointKind::Stand && j.lower == i && j.flush && j.flush_axis == ax &&
            j.flush_side == side)
            return false;
        if (j.kind == JointKind::Rest && j.upper == i && j.side == side) index = j.lower;
    }
    if (index < 0) return false;
    moved = s.planks[index];
    moved.center[ax] += side * grow;
    Box mb = plank_box(moved, s.plank);
    for (const Joint& j : s.joints) {
        if (j.kind != JointKind::Stand || j.upper != index || j.lower < 0) continue;
        if (j.flush && j.flush_axis == ax) return false;
        Box lb = plank_box(s.planks[j.lower], s.plank);
        for (int k = 0; k < 2; ++k)
            if (mb.min[k] < lb.min[k] - kTol || mb.max[k] > lb.max[k] + kTol) return false;
    }
    return clear_of_all(s, mb, index, i);
}

// Width-axis centres that keep every item of plank i covered.
std::pair<double, double> centre_range(const Shelf& s, int i) {
    const Plank& p = s.planks[i];
    int b = p.width_axis;
    double lo_c = -1e300, hi_c = 1e300;
    for (size_t k = 0; k < s.items.size(); ++k)
        if (s.item_plank[k] == i) {
            lo_c = std::max(lo_c, s.items[k].box.max[b] - s.plank.width / 2);
            hi_c = std::min(hi_c, s.items[k].box.min[b] + s.plank.width / 2);
        }
    return {lo_c, hi_c};
}

// Parallel planks must be aligned as seen from above; a plank with nothing attached may slide
// across its width (within what keeps its items covered) to line up with the other.
bool align(const Shelf& s, int ia, int ib, Plank& na, Plank& nb, double tol) {
    int b = na.width_axis;
    // Already aligned up to rounding; a plank a fraction of a millimetre off moves like any
    // other (only when nothing is attached to it and its items stay covered): sliding one with
    // verticals under it would leave them off its centre line.
    if (std::abs(na.center[b] - nb.center[b]) <= std::min(tol, kTol)) {
        nb.center[b] = na.center[b];
        return true;
    }
    auto try_move = [&](int i, Plank& moving, double goal) {
        if (has_joints(s, i)) return false;
        auto [l, h] = centre_range(s, i);
        if (goal < l - kTol || goal > h + kTol) return false;
        moving.center[b] = goal;
        return true;
    };
    return try_move(ia, na, nb.center[b]) || try_move(ib, nb, na.center[b]);
}

Plank make_vertical(const Plank& a, const PlankStock& st, double lo_a, double z0, double z1) {
    Plank v;
    v.orientation = Orientation::Vertical;
    v.width_axis = a.width_axis;
    v.center[a.length_axis()] = lo_a + st.thickness / 2;
    v.center[a.width_axis] = a.center[a.width_axis];
    v.center.z = (z0 + z1) / 2;
    v.length = z1 - z0;
    return v;
}

// Positions (min along the edge's axis) of a vertical plank of thickness T just past every
// obstacle crossing its column, in the direction `side`.
void add_clearing_candidates(const Shelf& s, const Plank& a, double z0, double z1, int side,
                             std::vector<double>& out) {
    int ax = a.length_axis(), b = a.width_axis;
    double T = s.plank.thickness, bl = a.center[b] - s.plank.width / 2,
           bh = a.center[b] + s.plank.width / 2;
    auto consider = [&](const Box& o) {
        if (std::min(o.max.z, z1) - std::max(o.min.z, z0) <= 0.01) return;
        if (std::min(o.max[b], bh) - std::max(o.min[b], bl) <= 0.01) return;
        out.push_back(side > 0 ? o.max[ax] : o.min[ax] - T);  // past it (the plank grows)
        out.push_back(side > 0 ? o.min[ax] - T : o.max[ax]);  // short of it (the end overhangs)
    };
    for (const Item& it : s.items) consider(it.box);
    for (const Zone& z : s.avoid) consider(z.box);
    for (const Plank& p : s.planks) consider(plank_box(p, s.plank));
}

// A vertical under end `side` that lies past the plank's other end (a short plank whose end
// overhangs more than the plank is long): the other end grows over it when nothing is attached
// there. False when the vertical cannot be brought under the plank; `grow` is what it costs.
// `other_free`: can_extend(s, i, -side), computed once by the caller for all its candidates.
bool bring_under(const Shelf& s, bool other_free, int side, double lo_a, Plank& a, double max_grow,
                 double& grow) {
    int ax = a.length_axis();
    const double T = s.plank.thickness;
    grow = 0;
    if (lo_a >= lo(a, s.plank, ax) - kTol && lo_a + T <= hi(a, s.plank, ax) + kTol) return true;
    bool past_other = side > 0 ? lo_a < lo(a, s.plank, ax) : lo_a + T > hi(a, s.plank, ax);
    if (!past_other || !other_free) return false;
    double t = side > 0 ? lo_a : lo_a + T;
    grow = std::abs(t - end_coord(a, -side));
    if (grow > max_grow) return false;
    a = extended_to(a, -side, t);
    return true;
}

bool length_ok(const Shelf& s, const Plank& p) {
    return p.length <= s.stock.length + kTol;
}

SnapOp snap_vertical(const Shelf& s, Edge e, int target, const SnapParams& prm) {
    const Plank& A = s.planks[e.plank];
    const Plank& B = s.planks[target];
    const double T = s.plank.thickness, W = s.plank.width;
    double h = A.center.z - B.center.z - T;
    if (h < prm.min_vertical) return {};
    int a = A.length_axis();
    bool parallel = B.length_axis() == a;
    Plank na = A, nb = B;
    if (parallel && !align(s, e.plank, target, na, nb, prm.align_tolerance)) return {};
    double e0 = end_coord(na, e.side), z0 = B.center.z + T / 2, z1 = A.center.z - T / 2;
    std::vector<double> cands = {e.side > 0 ? e0 - T : e0};
    if (parallel) {
        cands.push_back(lo(nb, s.plank, a));
        cands.push_back(hi(nb, s.plank, a) - T);
    } else {
        cands.push_back(nb.center[a] - W / 2);
        cands.push_back(nb.center[a] + W / 2 - T);
    }
    add_clearing_candidates(s, na, z0, z1, e.side, cands);
    // What is attached where does not depend on the candidate: asked once.
    const bool end_free = can_extend(s, e.plank, e.side),
               other_free = can_extend(s, e.plank, -e.side);
    const bool target_free[2] = {can_extend(s, target, -1), can_extend(s, target, +1)};
    SnapOp best;
    for (double lo_a : cands) {
        double t = e.side > 0 ? lo_a + T : lo_a, ext = e.side * (t - e0);
        if (ext < -prm.max_overhang - kTol || ext > prm.max_extension) continue;
        if (ext > kTol && !end_free) continue;
        double overhang = std::max(0.0, -ext);
        Plank a2 = ext > kTol ? extended_to(na, e.side, t) : na;
        double grow_other = 0;
        if (!bring_under(s, other_free, e.side, lo_a, a2, prm.max_extension, grow_other)) continue;
        Plank v = make_vertical(a2, s.plank, lo_a, z0, z1);
        Box vb = plank_box(v, s.plank);
        Plank b2 = nb;
        int bl = nb.length_axis();
        if (!parallel &&
            (vb.min[a] < nb.center[a] - W / 2 - kTol || vb.max[a] > nb.center[a] + W / 2 + kTol))
            continue;
        b2 = grown_to_contain(nb, vb.min[bl], vb.max[bl]);
        double ext_b = b2.length - nb.length;
        if (ext_b > prm.max_extension) continue;
        int carried = -1;
        Plank carried_to;
        bool blocked = false;
        for (int sd : {-1, 1}) {
            double grow =
                sd < 0 ? lo(nb, s.plank, bl) - vb.min[bl] : vb.max[bl] - hi(nb, s.plank, bl);
            if (grow <= kTol || target_free[sd > 0]) continue;
            if (!carry_support(s, target, sd, grow, carried, carried_to)) blocked = true;
        }
        if (blocked) continue;
        double cost = std::max(ext, 0.0) + grow_other + ext_b + h + prm.overhang_penalty * overhang;
        if (!(cost < best.cost - 1e-9)) continue;
        if (!length_ok(s, a2) || !length_ok(s, b2)) continue;
        if (!clear_of_all(s, vb, e.plank, target) ||
            !clear_of_all(s, plank_box(a2, s.plank), e.plank, target) ||
            !clear_of_all(s, plank_box(b2, s.plank), e.plank, target))
            continue;
        best.kind = SnapKind::Vertical;
        best.edge = e;
        best.target = target;
        best.cost = cost;
        best.new_a = a2;
        best.new_b = b2;
        best.vertical = v;
        best.overhang = overhang;
        best.carried = carried;
        best.carried_to = carried_to;
        Box bb = plank_box(b2, s.plank);
        best.flush = false;
        if (std::abs(vb.min[a] - bb.min[a]) < kTol) best.flush = true, best.flush_side = -1;
        if (std::abs(vb.max[a] - bb.max[a]) < kTol) best.flush = true, best.flush_side = +1;
        best.flush_axis = a;
    }
    return best;
}

SnapOp snap_merge(const Shelf& s, Edge e, int target, const SnapParams& prm) {
    const Plank& A = s.planks[e.plank];
    const Plank& B = s.planks[target];
    int a = A.length_axis();
    if (B.length_axis() != a || std::abs(A.center.z - B.center.z) > kTol) return {};
    if (!can_extend(s, e.plank, e.side) || !can_extend(s, target, -e.side)) return {};
    Plank na = A, nb = B;
    if (!align(s, e.plank, target, na, nb, prm.align_tolerance)) return {};
    double gap = e.side * (end_coord(nb, -e.side) - end_coord(na, e.side));
    if (gap < -kTol || gap > prm.max_extension) return {};
    Plank m = na;
    set_extent(m, std::min(end_coord(na, -1), end_coord(nb, -1)),
               std::max(end_coord(na, 1), end_coord(nb, 1)));
    if (!length_ok(s, m) || !clear_of_all(s, plank_box(m, s.plank), e.plank, target)) return {};
    SnapOp op;
    op.kind = SnapKind::Merge;
    op.edge = e;
    op.target = target;
    op.cost = std::max(0.0, gap);
    op.new_a = m;
    op.new_b = nb;
    return op;
}

SnapOp snap_butt(const Shelf& s, Edge e, int target, const SnapParams& prm) {
    const Plank& A = s.planks[e.plank];
    const Plank& B = s.planks[target];
    int a = A.length_axis(), b = A.width_axis;
    if (B.length_axis() != b || std::abs(A.center.z - B.center.z) > kTol) return {};
    const double W = s.plank.width;
    double e0 = end_coord(A, e.side), f = B.center[a] - e.side * W / 2;
    double gap = e.side * (f - e0);
    if (gap < -kTol || gap > prm.max_extension) return {};
    if (gap > kTol && !can_extend(s, e.plank, e.side)) return {};
    Plank a2 = gap > kTol ? extended_to(A, e.side, f) : A;
    double bl = A.center[b] - W / 2, bh = A.center[b] + W / 2;
    Plank b2 = grown_to_contain(B, bl, bh);
    if (bl < lo(B, s.plank, b) - kTol && !can_extend(s, target, -1)) return {};
    if (bh > hi(B, s.plank, b) + kTol && !can_extend(s, target, +1)) return {};
    double ext_b = b2.length - B.length;
    if (ext_b > prm.max_extension || !length_ok(s, a2) || !length_ok(s, b2)) return {};
    if (!clear_of_all(s, plank_box(a2, s.plank), e.plank, target) ||
        !clear_of_all(s, plank_box(b2, s.plank), e.plank, target))
        return {};
    SnapOp op;
    op.kind = SnapKind::Butt;
    op.edge = e;
    op.target = target;
    op.cost = std::max(0.0, gap) + ext_b;
    op.new_a = a2;
    op.new_b = b2;
    return op;
}

void erase_plank(Shelf& s, int gone, int into) {
    for (Joint& j : s.joints) {
        if (j.upper == gone) j.upper = into;
        if (j.lower == gone) j.lower = into;
        if (j.upper > gone) --j.upper;
        if (j.lower > gone) --j.lower;
    }
    for (int& p : s.item_plank) {
        if (p == gone) p = into;
        if (p > gone) --p;
    }
    s.planks.erase(s.planks.begin() + gone);
    for (size_t i = 0; i < s.planks.size(); ++i) s.planks[i].id = int(i);
}

}  // namespace

bool clear_of_all(const Shelf& s, const Box& b, int skip_a, int skip_b) {
    if (!inside_room(s, b)) return false;
    for (const Item& it : s.items)
        if (overlaps(b, it.box)) return false;
    for (const Zone& z : s.avoid)
        if (overlaps(b, z.box)) return false;
    for (size_t i = 0; i < s.planks.size(); ++i)
        if (int(i) != skip_a && int(i) != skip_b && overlaps(b, plank_box(s.planks[i], s.plank)))
            return false;
    return true;
}

bool edge_supported(const Shelf& s, Edge e) {
    for (const Joint& j : s.joints)
        if ((j.kind == JointKind::Rest || j.kind == JointKind::Butt) && j.upper == e.plank &&
            j.side == e.side)
            return true;
    return false;
}

std::vector<Edge> free_edges(const Shelf& s) {
    std::vector<Edge> out;
    for (size_t i = 0; i < s.planks.size(); ++i) {
        if (!s.planks[i].horizontal()) continue;
        for (int side : {-1, 1})
            if (!edge_supported(s, {int(i), side})) out.push_back({int(i), side});
    }
    return out;
}

SnapOp snap_to_plank(const Shelf& s, Edge e, int target, const SnapParams& p) {
    if (target == e.plank || !s.planks[target].horizontal()) return {};
    // Planks farther apart (seen from above) than any extension can bridge cannot snap.
    Box a = plank_box(s.planks[e.plank], s.plank), b = plank_box(s.planks[target], s.plank);
    double reach = p.max_extension + s.plank.width;
    for (int k = 0; k < 2; ++k)
        if (b.min[k] > a.max[k] + reach || a.min[k] > b.max[k] + reach) return {};
    if (b.min.z > a.max.z + kTol) return {};  // the edge must be at or above the target
    SnapOp best = snap_vertical(s, e, target, p);
    for (SnapOp op : {snap_merge(s, e, target, p), snap_butt(s, e, target, p)})
        if (op.valid() && op.cost < best.cost - 1e-9) best = op;
    return best;
}

SnapOp snap_to_ground(const Shelf& s, Edge e, const SnapParams& prm) {
    const Plank& A = s.planks[e.plank];
    const double T = s.plank.thickness;
    double z1 = A.center.z - T / 2, e0 = end_coord(A, e.side);
    if (z1 < prm.min_vertical || z1 > s.stock.length + kTol) return {};
    std::vector<double> cands = {e.side > 0 ? e0 - T : e0};
    add_clearing_candidates(s, A, 0, z1, e.side, cands);
    const bool end_free = can_extend(s, e.plank, e.side),
               other_free = can_extend(s, e.plank, -e.side);
    SnapOp best;
    for (double lo_a : cands) {
        double t = e.side > 0 ? lo_a + T : lo_a, ext = e.side * (t - e0);
        if (ext < -prm.max_overhang - kTol || ext > prm.max_extension) continue;
        if (ext > kTol && !end_free) continue;
        double overhang = std::max(0.0, -ext), grow_other = 0;
        Plank a2 = ext > kTol ? extended_to(A, e.side, t) : A;
        if (!bring_under(s, other_free, e.side, lo_a, a2, prm.max_extension, grow_other)) continue;
        double cost = z1 + std::max(ext, 0.0) + grow_other + prm.overhang_penalty * overhang;
        if (!(cost < best.cost - 1e-9)) continue;
        Plank v = make_vertical(a2, s.plank, lo_a, 0, z1);
        if (!length_ok(s, a2) || !clear_of_all(s, plank_box(v, s.plank), e.plank, -1) ||
            !clear_of_all(s, plank_box(a2, s.plank), e.plank, -1))
            continue;
        best.kind = SnapKind::Pillar;
        best.edge = e;
        best.cost = cost;
        best.new_a = a2;
        best.vertical = v;
        best.overhang = overhang;
    }
    return best;
}

namespace {

// The highest top of an item, zone or plank (other than `self`) under the box `col`, below
// `z1`; lowest = -1 when the column reaches the floor.
double obstacle_below(const Shelf& s, const Box& col, double z1, int self, Box& hit) {
    double best = -1;
    auto consider = [&](const Box& o) {
        if (o.max.z > z1 + kTol || o.max.z <= best) return;
        for (int k = 0; k < 2; ++k)
            if (std::min(o.max[k], col.max[k]) - std::max(o.min[k], col.min[k]) <= 0.01) return;
        best = o.max.z;
        hit = o;
    };
    for (const Item& it : s.items) consider(it.box);
    for (const Zone& z : s.avoid) consider(z.box);
    for (size_t i = 0; i < s.planks.size(); ++i)
        if (int(i) != self) consider(plank_box(s.planks[i], s.plank));
    return best;
}

}  // namespace

namespace {

// A bridge under the vertical at `lo_a` (its min along the edge's axis): laid `gap` above the
// obstacle the column meets, past that obstacle by a plank thickness on side `toward` (0: both
// sides), then grown over whatever else it would cut into, a few times.
SnapOp bridge_at(const Shelf& s, Edge e, double lo_a, int toward, const SnapParams& prm) {
    const Plank& A = s.planks[e.plank];
    const double T = s.plank.thickness, gap = 10;  // mm of air above the obstacle
    int a = A.length_axis();
    double e0 = end_coord(A, e.side), z1 = A.center.z - T / 2;
    Plank v = make_vertical(A, s.plank, lo_a, 0, z1);
    Box hit;
    double top = obstacle_below(s, plank_box(v, s.plank), z1, e.plank, hit);
    if (top < 0) return {};
    Plank br = A;
    br.center.z = top + gap + T / 2;
    double lo_b = toward > 0 ? lo_a : std::min(lo_a, hit.min[a] - T);
    double hi_b = toward < 0 ? lo_a + T : std::max(lo_a + T, hit.max[a] + T);
    if (hi_b - lo_b < prm.min_bridge) {  // longer on its free side
        if (toward < 0)
            lo_b = hi_b - prm.min_bridge;
        else
            hi_b = lo_b + prm.min_bridge;
    }
    for (int round = 0; round < 4; ++round) {
        set_extent(br, lo_b, hi_b);
        Box bb = plank_box(br, s.plank);
        bool grown = false;
        auto cover = [&](const Box& o) {
            if (grown || !overlaps(bb, o)) return;
            lo_b = std::min(lo_b, o.min[a] - T), hi_b = std::max(hi_b, o.max[a] + T);
            grown = true;
        };
        for (const Item& it : s.items) cover(it.box);
        for (const Zone& z : s.avoid) cover(z.box);
        for (const Plank& p : s.planks) cover(plank_box(p, s.plank));
        if (!grown) break;
    }
    set_extent(br, lo_b, hi_b);
    double z0 = top + gap + T;
    if (z1 - z0 < prm.min_vertical || !length_ok(s, br)) return {};
    v = make_vertical(A, s.plank, lo_a, z0, z1);
    if (!clear_of_all(s, plank_box(br, s.plank), -1, -1) ||
        !clear_of_all(s, plank_box(v, s.plank), e.plank, -1))
        return {};
    SnapOp op;
    op.kind = SnapKind::Bridge;
    op.edge = e;
    op.overhang = std::max(0.0, e.side > 0 ? e0 - (lo_a + T) : lo_a - e0);
    op.cost = br.length + (z1 - z0) + prm.overhang_penalty * op.overhang;
    op.new_a = A;
    op.vertical = v;
    op.bridge = br;
    op.new_b = br;
    return op;
}

}  // namespace

std::vector<SnapOp> snap_bridges(const Shelf& s, Edge e, const SnapParams& prm) {
    const Plank& A = s.planks[e.plank];
    const double T = s.plank.thickness;
    int a = A.length_axis();
    double e0 = end_coord(A, e.side), at_end = e.side > 0 ? e0 - T : e0;
    // The vertical may stand anywhere within max_overhang of the end, under the plank.
    double reach_lo = e.side > 0 ? std::max(lo(A, s.plank, a), at_end - prm.max_overhang) : e0;
    double reach_hi = e.side > 0 ? at_end : std::min(hi(A, s.plank, a) - T, e0 + prm.max_overhang);
    std::vector<double> spots = {at_end};
    Box hit;
    Plank v = make_vertical(A, s.plank, at_end, 0, A.center.z - T / 2);
    if (obstacle_below(s, plank_box(v, s.plank), A.center.z - T / 2, e.plank, hit) >= 0) {
        // Nearest to either edge of the obstacle, so that a one-sided bridge's end over it is
        // within reach of a vertical beside it.
        spots.push_back(std::clamp(hit.min[a], reach_lo, reach_hi));
        spots.push_back(std::clamp(hit.max[a] - T, reach_lo, reach_hi));
    }
    std::vector<SnapOp> out;
    for (double lo_a : spots)
        for (int toward : {0, -1, 1}) {
            SnapOp op = bridge_at(s, e, lo_a, toward, prm);
            if (!op.valid()) continue;
            bool seen = false;
            for (const SnapOp& o : out)
                seen = seen || (std::abs(o.vertical.center[a] - op.vertical.center[a]) < kTol &&
                                std::abs(o.bridge.center[a] - op.bridge.center[a]) < kTol &&
                                std::abs(o.bridge.length - op.bridge.length) < kTol &&
                                std::abs(o.bridge.center.z - op.bridge.center.z) < kTol);
            if (!seen) out.push_back(op);
        }
    std::stable_sort(out.begin(), out.end(),
                     [](const SnapOp& x, const SnapOp& y) { return x.cost < y.cost; });
    return out;
}

SnapOp snap_bridge(const Shelf& s, Edge e, const SnapParams& prm) {
    std::vector<SnapOp> all = snap_bridges(s, e, prm);
    return all.empty() ? SnapOp{} : all.front();
}

void apply_snap(Shelf& s, const SnapOp& op) {
    int A = op.edge.plank, B = op.target;
    if (op.kind == SnapKind::Bridge) {
        B = int(s.planks.size());
        s.planks.push_back(op.bridge);
        s.planks.back().id = B;
    }
    int id_a = s.planks[A].id;
    s.planks[A] = op.new_a;
    s.planks[A].id = id_a;
    if (op.kind == SnapKind::Merge) {
        erase_plank(s, B, A);
        return;
    }
    if (op.carried >= 0) {
        int id_c = s.planks[op.carried].id;
        s.planks[op.carried] = op.carried_to;
        s.planks[op.carried].id = id_c;
    }
    if (B >= 0) {
        int id_b = s.planks[B].id;
        s.planks[B] = op.new_b;
        s.planks[B].id = id_b;
    }
    if (op.kind == SnapKind::Butt) {
        s.joints.push_back({JointKind::Butt, A, B, op.edge.side});
        return;
    }
    int v = int(s.planks.size());
    s.planks.push_back(op.vertical);
    s.planks.back().id = v;
    Joint rest{JointKind::Rest, A, v, op.edge.side};
    rest.overhang = op.overhang;
    s.joints.push_back(rest);
    Joint stand{JointKind::Stand, v, B, 0};
    stand.flush = op.flush;
    stand.flush_axis = op.flush_axis;
    stand.flush_side = op.flush_side;
    s.joints.push_back(stand);
}

std::vector<LinearConstraint> connection_constraints(const Shelf& s, const Joint& j) {
    const PlankStock& st = s.plank;
    const Plank& U = s.planks[j.upper];
    std::vector<LinearConstraint> out;
    auto f = [&](int i, int axis, int side) { return face_expr(s.planks[i], i, st, axis, side); };
    auto var = [](int i, int k) { return LinearExpr{{{var_index(i, k), 1.0}}, 0}; };
    switch (j.kind) {
        case JointKind::Rest: {  // vertical j.lower under the end j.side of horizontal j.upper
            int a = U.length_axis(), b = U.width_axis;
            out.push_back(
                equal(f(j.lower, 2, +1), f(j.upper, 2, -1), "rest: vertical top = plank bottom"));
            LinearExpr end = f(j.upper, a, j.side);
            end.constant -= j.side * j.overhang;
            out.push_back(equal(f(j.lower, a, j.side), end, "rest: vertical under plank end"));
            out.push_back(
                equal(var(j.lower, b), var(j.upper, b), "rest: vertical centred on plank width"));
            break;
        }
        case JointKind::Stand: {  // vertical j.upper on horizontal j.lower (or the floor)
            if (j.lower < 0) {
                out.push_back(equal(f(j.upper, 2, -1), LinearExpr{}, "stand: pillar on the floor"));
                break;
            }
            const Plank& L = s.planks[j.lower];
            out.push_back(
                equal(f(j.upper, 2, -1), f(j.lower, 2, +1), "stand: vertical bottom = plank top"));
            if (U.width_axis == L.width_axis)
                out.push_back(equal(var(j.upper, L.width_axis), var(j.lower, L.width_axis),
                                    "stand: parallel planks aligned"));
            if (j.flush)
                out.push_back(equal(f(j.upper, j.flush_axis, j.flush_side),
                                    f(j.lower, j.flush_axis, j.flush_side),
                                    "stand: vertical flush with plank face"));
            break;
        }
        case JointKind::Butt: {
            int a = U.length_axis();
            out.push_back(
                equal(f(j.upper, a, j.side), f(j.lower, a, -j.side), "butt: end touches side"));
            out.push_back(equal(var(j.upper, 2), var(j.lower, 2), "butt: same level"));
            break;
        }
    }
    return out;
}

std::vector<LinearConstraint> shelf_constraints(const Shelf& s) {
    std::vector<LinearConstraint> out;
    for (size_t k = 0; k < s.items.size(); ++k) {
        int p = s.item_plank[k];
        if (p < 0) continue;
        LinearExpr top = face_expr(s.planks[p], p, s.plank, 2, +1);
        out.push_back(equal(top, LinearExpr{{}, s.items[k].box.min.z},
                            "item '" + s.items[k].name + "' rests on plank"));
    }
    for (const Joint& j : s.joints)
        for (LinearConstraint& c : connection_constraints(s, j)) out.push_back(std::move(c));
    return out;
}

}  // namespace fab::shelf
