#include "shelf/synthesis.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/progress.h"

namespace fab::shelf {
namespace {

Shelf empty_shelf(const Spec& spec) {
    Shelf s;
    s.plank = spec.plank;
    s.stock = spec.stock;
    s.items = spec.items;
    s.avoid = spec.avoid;
    s.has_room = spec.has_room;
    s.room = spec.room;
    s.wood_density = spec.wood_density;
    s.material = spec.material;
    s.item_plank.assign(spec.items.size(), -1);
    return s;
}

// The plank under a set of items (same level): length along `la`, clamped into the room.
// `margin` mm of plank beyond the items at each end (where the room allows) leaves room for a
// vertical plank to stand on the end beside the items (Fig. 3.7 without growing the plank).
Plank plank_under(const Shelf& s, const std::vector<int>& items, int la, double min_len,
                  double margin) {
    int wa = 1 - la;
    Box u{{1e300, 1e300, 0}, {-1e300, -1e300, 0}};
    for (int k : items)
        for (int ax = 0; ax < 2; ++ax) {
            u.min[ax] = std::min(u.min[ax], s.items[k].box.min[ax]);
            u.max[ax] = std::max(u.max[ax], s.items[k].box.max[ax]);
        }
    Plank p;
    p.width_axis = wa;
    double lo_l = u.min[la] - margin, hi_l = u.max[la] + margin;
    if (s.has_room) {
        lo_l = std::min(u.min[la], std::max(lo_l, s.room.min[la]));
        hi_l = std::max(u.max[la], std::min(hi_l, s.room.max[la]));
    }
    p.length = std::max(hi_l - lo_l, min_len);
    p.center[la] = (lo_l + hi_l) / 2;
    p.center[wa] = (u.min[wa] + u.max[wa]) / 2;
    p.center.z = s.items[items[0]].box.min.z - s.plank.thickness / 2;
    if (s.has_room) {
        double W = s.plank.width;
        double lo_c = std::max(s.room.min[wa] + W / 2, u.max[wa] - W / 2);
        double hi_c = std::min(s.room.max[wa] - W / 2, u.min[wa] + W / 2);
        if (lo_c <= hi_c) p.center[wa] = std::clamp(p.center[wa], lo_c, hi_c);
        double half = p.length / 2;
        double lo_c2 = std::max(s.room.min[la] + half, u.max[la] - half);
        double hi_c2 = std::min(s.room.max[la] - half, u.min[la] + half);
        if (lo_c2 <= hi_c2) p.center[la] = std::clamp(p.center[la], lo_c2, hi_c2);
    }
    return p;
}

// What a plank box would cut into, or "" when clear.
std::string blocker(const Shelf& s, const Box& b, int self) {
    if (s.has_room)
        for (int k = 0; k < 3; ++k)
            if (b.min[k] < s.room.min[k] - 1e-6 || b.max[k] > s.room.max[k] + 1e-6)
                return "the room's walls";
    for (const Item& it : s.items)
        if (overlaps(b, it.box)) return "item '" + it.name + "'";
    for (const Zone& z : s.avoid)
        if (overlaps(b, z.box)) return "avoid zone '" + z.name + "'";
    for (size_t i = 0; i < s.planks.size(); ++i)
        if (int(i) != self && overlaps(b, plank_box(s.planks[i], s.plank)))
            return "the plank of " + item_names(s, int(i));
    return "";
}

}  // namespace

std::string item_names(const Shelf& s, int plank) {
    std::string out;
    for (size_t k = 0; k < s.items.size(); ++k)
        if (s.item_plank[k] == plank) out += (out.empty() ? "'" : ", '") + s.items[k].name + "'";
    return out;
}

std::vector<SnapOp> edge_operations(const Shelf& s, Edge e, const SnapParams& p) {
    std::vector<SnapOp> ops;
    for (size_t t = 0; t < s.planks.size(); ++t) {
        SnapOp op = snap_to_plank(s, e, int(t), p);
        if (op.valid()) ops.push_back(op);
    }
    SnapOp g = snap_to_ground(s, e, p);
    if (g.valid()) ops.push_back(g);
    return ops;
}

std::vector<SnapOp> all_operations(const Shelf& s, const SnapParams& p) {
    std::vector<SnapOp> ops;
    for (Edge e : free_edges(s)) {
        std::vector<SnapOp> of_e = edge_operations(s, e, p);
        ops.insert(ops.end(), of_e.begin(), of_e.end());
    }
    std::stable_sort(ops.begin(), ops.end(),
                     [](const SnapOp& a, const SnapOp& b) { return a.cost < b.cost; });
    return ops;
}

namespace {

// The first free edge that no operation can hold any more, or plank -1.
Edge dead_edge(const Shelf& s, const SnapParams& p) {
    for (Edge e : free_edges(s)) {
        bool any = snap_to_ground(s, e, p).valid();
        for (size_t t = 0; t < s.planks.size() && !any; ++t)
            any = snap_to_plank(s, e, int(t), p).valid();
        if (!any) return e;
    }
    return {};
}

// Index of the operation drawn with probability favouring less wood: exp(-(cost - best) / T).
size_t draw(const std::vector<SnapOp>& ops, const std::vector<bool>& tried, double temperature,
            std::mt19937_64& rng) {
    double cmin = 1e300;
    for (size_t i = 0; i < ops.size(); ++i)
        if (!tried[i]) cmin = std::min(cmin, ops[i].cost);
    std::vector<double> w(ops.size(), 0.0);
    double total = 0;
    for (size_t i = 0; i < ops.size(); ++i)
        if (!tried[i]) total += w[i] = std::exp(-(ops[i].cost - cmin) / temperature);
    double r = uniform01(rng) * total;
    size_t last = 0;
    for (size_t i = 0; i < ops.size(); ++i) {
        if (tried[i]) continue;
        last = i;
        r -= w[i];
        if (r < 0) return i;
    }
    return last;
}

void count(SynthesisStats* st, SnapKind k) {
    if (!st) return;
    ++st->operations;
    if (k == SnapKind::Merge) ++st->merges;
    if (k == SnapKind::Vertical) ++st->verticals;
    if (k == SnapKind::Butt) ++st->butts;
    if (k == SnapKind::Pillar) ++st->pillars;
}

}  // namespace

void make_stable(Shelf& s, const SynthesisParams& p, SynthesisStats* stats) {
    for (int round = 0; round < p.max_stability_pillars; ++round) {
        StabilityReport st = check_stability(s, p.stability);
        if (st.stable) return;
        SnapOp best;
        double best_gain = 0;
        for (size_t g = 0; g < st.components.size(); ++g) {
            const ComponentStability& c = st.components[g];
            double before = std::min(c.margin_loaded, c.margin_unloaded);
            if (before >= p.stability.min_margin) continue;
            for (int pl : c.planks) {
                if (!s.planks[pl].horizontal()) continue;
                for (int side : {-1, 1}) {
                    bool has_vertical = false;
                    for (const Joint& j : s.joints)
                        if (j.kind == JointKind::Rest && j.upper == pl && j.side == side)
                            has_vertical = true;
                    if (has_vertical) continue;
                    SnapOp op = snap_to_ground(s, {pl, side}, p.snap);
                    if (!op.valid()) continue;
                    Shelf trial = s;
                    apply_snap(trial, op);
                    StabilityReport after = check_stability(trial, p.stability);
                    const ComponentStability& tc = after.components[connected_groups(trial)[pl]];
                    double m = std::min(tc.margin_loaded, tc.margin_unloaded);
                    double gain = m - before;
                    if (gain > 1e-6 && (!best.valid() || op.cost / gain < best.cost / best_gain)) {
                        best = op;
                        best_gain = gain;
                    }
                }
            }
        }
        if (!best.valid()) return;
        apply_snap(s, best);
        count(stats, SnapKind::Pillar);
    }
}

namespace {

// Orientation from the footprint: the length along the item's longer side, except that an item
// fitting the plank width either way follows the orientation most other items impose.
int length_axis_for(const Spec& spec, size_t k) {
    int along_x = 0, along_y = 0;
    for (const Item& it : spec.items) {
        Vec3 d = it.box.size();
        if (std::max(d.x, d.y) <= spec.plank.width) continue;
        (d.x >= d.y ? along_x : along_y)++;
    }
    Vec3 d = spec.items[k].box.size();
    if (std::max(d.x, d.y) <= spec.plank.width) return along_y > along_x ? 1 : 0;
    return d.x >= d.y ? 0 : 1;
}

// Every plank that could hold item k alone: both orientations where the footprint fits the
// width, no end margin, and each position across the width that keeps the footprint covered and
// stands just clear of an obstacle. Sets `pl` to the first clear one; otherwise `why` names what
// the plank under the footprint would cut into (then no plank can hold the item at all).
bool clear_plank_under(const Shelf& s, const Spec& spec, int k, const SynthesisParams& p, Plank& pl,
                       std::string& why) {
    const Box& it = spec.items[k].box;
    const double W = s.plank.width;
    for (int la : {length_axis_for(spec, size_t(k)), 1 - length_axis_for(spec, size_t(k))}) {
        int wa = 1 - la;
        if (it.max[wa] - it.min[wa] > W + 1e-9) continue;
        Plank base = plank_under(s, {k}, la, p.min_horizontal, 0);
        std::vector<double> lows = {it.max[wa] - W, it.min[wa], base.center[wa] - W / 2};
        if (s.has_room) lows.insert(lows.end(), {s.room.min[wa], s.room.max[wa] - W});
        auto add = [&](const Box& o) {
            if (o.max[la] <= it.min[la] || o.min[la] >= it.max[la]) return;
            lows.push_back(o.max[wa]);
            lows.push_back(o.min[wa] - W);
        };
        for (const Item& o : s.items) add(o.box);
        for (const Zone& z : s.avoid) add(z.box);
        for (const Plank& q : s.planks) add(plank_box(q, s.plank));
        for (double low : lows) {
            if (low < it.max[wa] - W - 1e-9 || low > it.min[wa] + 1e-9) continue;
            Plank c = base;
            c.center[wa] = low + W / 2;
            if (blocker(s, plank_box(c, s.plank), -1).empty()) {
                pl = c;
                return true;
            }
        }
        if (why.empty()) why = blocker(s, plank_box(base, s.plank), -1);
    }
    return false;
}

}  // namespace

Shelf initial_shelf(const Spec& spec, const SynthesisParams& p) {
    Shelf s = empty_shelf(spec);
    std::vector<int> order(spec.items.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = int(k);
    for (int k : order) {
        int la = length_axis_for(spec, size_t(k));
        Plank pl = plank_under(s, {k}, la, p.min_horizontal, p.end_margin);
        std::string hit = blocker(s, plank_box(pl, s.plank), -1);
        if (!hit.empty() && hit.rfind("the plank", 0) == 0) {
            // Side by side at one level: share the plank if all the items fit on one.
            for (size_t i = 0; i < s.planks.size(); ++i) {
                if (std::abs(s.planks[i].center.z - pl.center.z) > 1e-6) continue;
                if (!overlaps(plank_box(pl, s.plank), plank_box(s.planks[i], s.plank))) continue;
                std::vector<int> group = {k};
                for (size_t q = 0; q < s.items.size(); ++q)
                    if (s.item_plank[q] == int(i)) group.push_back(int(q));
                int gla = s.planks[i].length_axis();
                Plank shared = plank_under(s, group, gla, p.min_horizontal, p.end_margin);
                double wspan = -1e300, wmin = 1e300;
                for (int q : group) {
                    wspan = std::max(wspan, s.items[q].box.max[1 - gla]);
                    wmin = std::min(wmin, s.items[q].box.min[1 - gla]);
                }
                if (wspan - wmin > s.plank.width + 1e-9 || shared.length > s.stock.length) continue;
                if (!blocker(s, plank_box(shared, s.plank), int(i)).empty()) continue;
                shared.id = int(i);
                s.planks[i] = shared;
                s.item_plank[k] = int(i);
                hit.clear();
                break;
            }
            if (hit.empty()) continue;
        }
        if (!hit.empty()) {
            std::string why;
            if (clear_plank_under(s, spec, k, p, pl, why))
                hit.clear();
            else if (!why.empty())
                hit = why;
        }
        if (!hit.empty())
            throw InputError("", "item '" + spec.items[k].name +
                                     "' cannot be supported: a plank under it would cut into " +
                                     hit);
        pl.id = int(s.planks.size());
        s.item_plank[k] = pl.id;
        s.planks.push_back(pl);
    }
    return s;
}

Shelf synthesize(const Spec& spec, const SynthesisParams& p, std::mt19937_64* rng,
                 SynthesisStats* stats) {
    Shelf s = initial_shelf(spec, p);
    const long ends = long(free_edges(s).size());
    Progress bar("shelf synthesis", ends);
    while (!free_edges(s).empty()) {
        bar.set(ends - long(free_edges(s).size()));
        Edge dead = dead_edge(s, p.snap);
        std::vector<SnapOp> ops =
            dead.plank < 0 ? all_operations(s, p.snap) : std::vector<SnapOp>{};
        // Take the cheapest (or a drawn) operation that leaves every other end some way to be held.
        std::vector<bool> tried(ops.size(), false);
        bool applied = false;
        std::string victim = dead.plank >= 0 ? item_names(s, dead.plank) : "";
        for (size_t n = 0; n < ops.size() && !applied; ++n) {
            size_t i = rng ? draw(ops, tried, p.variation_temperature, *rng) : n;
            tried[i] = true;
            Shelf trial = s;
            apply_snap(trial, ops[i]);
            Edge d = dead_edge(trial, p.snap);
            if (d.plank >= 0) {
                if (victim.empty()) victim = item_names(trial, d.plank);
                continue;
            }
            s = std::move(trial);
            count(stats, ops[i].kind);
            applied = true;
        }
        if (!applied) {
            if (victim.empty()) victim = item_names(s, free_edges(s).front().plank);
            throw InputError("", "item " + victim +
                                     " cannot be supported: every way to hold an end of its plank "
                                     "runs into an item, "
                                     "an avoid zone, the walls or the stock length");
        }
    }
    make_stable(s, p, stats);
    for (size_t i = 0; i < s.planks.size(); ++i) s.planks[i].id = int(i);
    s.constraints = shelf_constraints(s);
    if (stats) stats->stable = check_stability(s, p.stability).stable;
    return s;
}

Shelf synthesize_variation(const Spec& spec, std::mt19937_64& rng, const SynthesisParams& p,
                           int attempts) {
    for (int k = 1;; ++k) {
        try {
            return synthesize(spec, p, &rng);
        } catch (const InputError&) {
            if (k >= attempts) throw;
        }
    }
}

Shelf synthesize_robust(const Spec& spec, const SynthesisParams& p, int attempts,
                        bool* used_variation) {
    if (used_variation) *used_variation = false;
    Shelf greedy;
    std::string failure;
    try {
        greedy = synthesize(spec, p);
        if (check_stability(greedy, p.stability).stable) return greedy;
    } catch (const InputError& e) {
        failure = e.what();
    }
    SynthesisParams q = p;
    q.variation_temperature = 50;
    std::mt19937_64 rng(1);
    Shelf best;
    double best_wood = 1e300;
    for (int k = 0; k < attempts; ++k) {
        try {
            Shelf s = synthesize(spec, q, &rng);
            if (!check_stability(s, p.stability).stable) continue;
            if (wood_length(s) < best_wood) best_wood = wood_length(s), best = std::move(s);
        } catch (const InputError&) {
        }
    }
    if (best_wood == 1e300) {
        if (failure.empty()) return greedy;  // it holds every item; make_stable could not do more
        throw InputError("", failure);
    }
    if (used_variation) *used_variation = true;
    return best;
}

Shelf naive_shelf(const Spec& spec, const SynthesisParams& p) {
    Shelf s = empty_shelf(spec);
    for (size_t k = 0; k < spec.items.size(); ++k) {
        int la = length_axis_for(spec, k);
        Plank pl = plank_under(s, {int(k)}, la, p.min_horizontal, 0);
        pl.id = int(s.planks.size());
        s.item_plank[k] = pl.id;
        s.planks.push_back(pl);
        int a = int(s.planks.size()) - 1;
        for (int side : {-1, 1}) {
            Plank v;
            v.orientation = Orientation::Vertical;
            v.width_axis = pl.width_axis;
            double e = pl.center[la] + side * pl.length / 2;
            v.center[la] = e - side * s.plank.thickness / 2;
            v.center[pl.width_axis] = pl.center[pl.width_axis];
            v.length = pl.center.z - s.plank.thickness / 2;
            v.center.z = v.length / 2;
            v.id = int(s.planks.size());
            s.planks.push_back(v);
            s.joints.push_back({JointKind::Rest, a, v.id, side});
            s.joints.push_back({JointKind::Stand, v.id, -1, 0});
        }
    }
    s.constraints = shelf_constraints(s);
    return s;
}

double wood_length(const Shelf& s) {
    double w = 0;
    for (const Plank& p : s.planks) w += p.length;
    return w;
}

}  // namespace fab::shelf
