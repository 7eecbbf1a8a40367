// The descending-chain condition of support_proof.h as a top-down sweep over free intervals.
#include "shelf/support_proof.h"

#include <algorithm>
#include <cmath>

#include "shelf/synthesis.h"

namespace fab::shelf {
namespace {

constexpr double kTol = 0.01;  // as overlaps(): touching faces do not collide

using Intervals = std::vector<std::pair<double, double>>;  // closed, sorted, disjoint

// An obstacle seen in the band: its extent along the plank's length axis and in z.
struct Obstacle {
    double x0, x1, z0, z1;
    std::string name, kind;  // kind: "items" or "avoid zones"
};

// One plank's view of the wall: the obstacles crossing every position of its band and the room
// along its length axis.
struct Scene {
    int a = 0;                   // length axis of the planks
    double d0 = -1e7, d1 = 1e7;  // the room along a
    double T = 18, h = 18, minv = 20, overhang = 250, stock = 2400;
    std::vector<Obstacle> obstacles;
};

struct Group {
    int plank = -1;
    double lo_a = 1e300, hi_a = -1e300, z = 0;  // items' extent along a; their bottom
    double c_lo = -1e300, c_hi = 1e300;         // centres across the width that cover them
};

Group group_of(const Shelf& s, int plank) {
    Group g;
    g.plank = plank;
    const Plank& p = s.planks[size_t(plank)];
    int a = p.length_axis(), b = p.width_axis;
    const double W = s.plank.width;
    for (size_t k = 0; k < s.items.size(); ++k) {
        if (s.item_plank[k] != plank) continue;
        const Box& it = s.items[k].box;
        g.lo_a = std::min(g.lo_a, it.min[a]);
        g.hi_a = std::max(g.hi_a, it.max[a]);
        g.z = it.min.z;
        g.c_lo = std::max(g.c_lo, it.max[b] - W / 2);
        g.c_hi = std::min(g.c_hi, it.min[b] + W / 2);
    }
    if (s.has_room) {
        g.c_lo = std::max(g.c_lo, s.room.min[b] + W / 2);
        g.c_hi = std::min(g.c_hi, s.room.max[b] - W / 2);
    }
    return g;
}

Scene scene_of(const Shelf& s, const Group& g, const SnapParams& p) {
    Scene sc;
    const Plank& pl = s.planks[size_t(g.plank)];
    sc.a = pl.length_axis();
    int b = pl.width_axis;
    const double W = s.plank.width;
    sc.T = s.plank.thickness;
    sc.h = std::min(sc.T, p.min_vertical);
    sc.minv = p.min_vertical;
    sc.overhang = p.max_overhang;
    sc.stock = s.stock.length;
    if (s.has_room) sc.d0 = s.room.min[sc.a], sc.d1 = s.room.max[sc.a];
    // Across the width, what every band position covers: [c_hi - W/2, c_lo + W/2].
    double core_lo = g.c_hi - W / 2, core_hi = g.c_lo + W / 2;
    auto add = [&](const Box& o, const std::string& name, const char* kind) {
        if (std::min(o.max[b], core_hi) - std::max(o.min[b], core_lo) <= kTol) return;
        sc.obstacles.push_back({o.min[sc.a], o.max[sc.a], o.min.z, o.max.z, name, kind});
    };
    for (const Item& it : s.items) add(it.box, "item '" + it.name + "'", "items");
    for (const Zone& z : s.avoid) add(z.box, "avoid zone '" + z.name + "'", "avoid zones");
    return sc;
}

void note(std::vector<std::string>& names, const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
}

// The longest extent along a of a plank at slab (z0, z0 + T) that contains [lo, hi] and is
// clear, within the stock length; the obstacles and walls that end it go to `why`.
std::pair<double, double> clear_extent(const Scene& sc, double z0, double lo, double hi,
                                       std::vector<std::string>* why) {
    double L = std::max(sc.d0, hi - sc.stock), R = std::min(sc.d1, lo + sc.stock);
    const Obstacle *left = nullptr, *right = nullptr;
    for (const Obstacle& o : sc.obstacles) {
        if (std::min(o.z1, z0 + sc.T) - std::max(o.z0, z0) <= kTol) continue;
        if (o.x1 <= lo + kTol && o.x1 > L) L = o.x1, left = &o;
        if (o.x0 >= hi - kTol && o.x0 < R) R = o.x0, right = &o;
    }
    if (why) {
        for (const Obstacle* o : {left, right})
            if (o) note(*why, o->name);
        if ((!left && L == sc.d0) || (!right && R == sc.d1)) note(*why, "the room's walls");
        if ((!left && L == hi - sc.stock) || (!right && R == lo + sc.stock))
            note(*why, "the stock length");
    }
    return {L, R};
}

// Positions of the box's low side along a, within the room, where no obstacle active by
// `active(lo, hi)` (the obstacle's z-extent grown by the box) is in the way.
template <class Active>
Intervals free_positions(const Scene& sc, Active active) {
    std::vector<std::pair<double, double>> cut;
    for (const Obstacle& o : sc.obstacles)
        if (active(o.z0 - sc.h + kTol, o.z1 - kTol))
            cut.push_back({o.x0 - sc.T + kTol, o.x1 - kTol});
    std::sort(cut.begin(), cut.end());
    Intervals out;
    double at = sc.d0, end = sc.d1 - sc.T;
    for (auto [l, r] : cut) {
        if (l > at) out.push_back({at, std::min(l, end)});
        at = std::max(at, r);
        if (at > end) break;
    }
    if (at <= end) out.push_back({at, end});
    while (!out.empty() && out.back().first > out.back().second) out.pop_back();
    return out;
}

Intervals intersect(const Intervals& u, const Intervals& v) {
    Intervals out;
    for (size_t i = 0, j = 0; i < u.size() && j < v.size();) {
        double l = std::max(u[i].first, v[j].first), r = std::min(u[i].second, v[j].second);
        if (l <= r) out.push_back({l, r});
        (u[i].second < v[j].second ? i : j)++;
    }
    return out;
}

// The free intervals that the reached set touches (sideways along a plank laid there).
Intervals components_touched(const Intervals& reached, const Intervals& free) {
    Intervals out;
    for (auto [l, r] : free)
        for (auto [x, y] : reached)
            if (x <= r && l <= y) {
                out.push_back({l, r});
                break;
            }
    return out;
}

// The obstacles active by `active` that cut into the reached positions: what stops the chain
// going down there (the room's walls only bound it sideways; clear_extent names them).
template <class Active>
void note_blockers(const Scene& sc, const Intervals& reached, Active active,
                   std::vector<std::string>& why) {
    if (reached.empty()) return;
    for (const Obstacle& o : sc.obstacles) {
        if (!active(o.z0 - sc.h + kTol, o.z1 - kTol)) continue;
        for (auto [l, r] : reached)
            if (o.x0 - sc.T + kTol < r && o.x1 - kTol > l) {
                note(why, o.name);
                break;
            }
    }
}

struct Terminal {
    double z;
    Intervals at;  // box positions on top of another item's plank
};

bool touches_terminal(const Intervals& reached, double z, const std::vector<Terminal>& terms) {
    for (const Terminal& t : terms)
        if (std::abs(t.z - z) < 1e-9 && !intersect(reached, t.at).empty()) return true;
    return false;
}

// The top-down sweep from the box under the end's reach: true when the floor or a terminal is
// reached.
bool descends(const Scene& sc, double zb, Intervals reached, const std::vector<Terminal>& terms,
              std::vector<std::string>& why) {
    // The first vertical: min_vertical straight down before any plank can be laid.
    double z_start = zb - sc.h, z1 = zb - sc.minv - sc.h, z_low = std::max(z1, 0.0);
    auto column = [&](double lo, double hi) { return lo < z_start && hi > z_low; };
    note_blockers(sc, reached, column, why);
    reached = intersect(reached, free_positions(sc, column));
    if (reached.empty()) return false;
    if (z1 <= 0) return zb >= sc.minv;
    std::vector<double> levels = {z1, 0};
    for (const Obstacle& o : sc.obstacles)
        for (double z : {o.z0 - sc.h + kTol, o.z1 - kTol})
            if (z > 0 && z < z1) levels.push_back(z);
    for (const Terminal& t : terms)
        if (t.z > 0 && t.z < z1) levels.push_back(t.z);
    std::sort(levels.rbegin(), levels.rend());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    for (size_t k = 0; k < levels.size(); ++k) {
        double z = levels[k];
        auto at_level = [&](double lo, double hi) { return lo < z && hi > z; };
        reached = components_touched(reached, free_positions(sc, at_level));
        if (z <= 0 || touches_terminal(reached, z, terms)) return true;
        double below = levels[k + 1];
        auto in_strip = [&](double lo, double hi) { return lo < z && hi > below; };
        note_blockers(sc, reached, in_strip, why);
        Intervals free = free_positions(sc, in_strip);
        reached = components_touched(intersect(reached, free), free);
        if (reached.empty()) return false;
    }
    return true;
}

bool bands_meet(const Group& u, const Group& v) {
    return std::max(u.c_lo, v.c_lo) <= std::min(u.c_hi, v.c_hi) + 1e-9;
}

// One end of plank group g: held by a merge or butt with another item's plank at its level, or
// by a descending chain.
bool end_holdable(const Shelf& s, const std::vector<Group>& groups, const Group& g, int side,
                  const SnapParams& p, std::vector<std::string>& level,
                  std::vector<std::string>& why) {
    Scene sc = scene_of(s, g, p);
    const double T = sc.T, zb = g.z - T;
    auto [L, R] = clear_extent(sc, zb, g.lo_a, g.hi_a, &level);
    std::vector<Terminal> terms;
    for (const Group& o : groups) {
        if (o.plank == g.plank || !bands_meet(g, o)) continue;
        if (std::abs(o.z - g.z) < 1e-6) {
            bool on_side = side > 0 ? o.lo_a >= g.hi_a - kTol && o.lo_a <= R + kTol
                                    : o.hi_a <= g.lo_a + kTol && o.hi_a >= L - kTol;
            if (on_side) return true;
            continue;
        }
        auto [l, r] = clear_extent(sc, o.z - T, o.lo_a, o.hi_a, nullptr);
        if (r - l >= T) terms.push_back({o.z, {{l, r - T}}});
    }
    // Where the vertical under this end may stand: within max_overhang of the end, the end
    // anywhere the plank can reach.
    Intervals start = side > 0 ? Intervals{{std::max(L, g.hi_a - T - sc.overhang), R - T}}
                               : Intervals{{L, std::min(R - T, g.lo_a + sc.overhang)}};
    if (start[0].first > start[0].second) return false;
    return descends(sc, zb, start, terms, why);
}

std::string join_kinds(const Scene& sc, const std::vector<std::string>& names) {
    bool items = false, zones = false, walls = false, stock = false;
    for (const std::string& n : names) {
        walls = walls || n == "the room's walls";
        stock = stock || n == "the stock length";
        for (const Obstacle& o : sc.obstacles)
            if (o.name == n) (o.kind == "items" ? items : zones) = true;
    }
    std::string out;
    for (auto [on, what] : {std::pair{items, "items"},
                            {zones, "avoid zones"},
                            {walls, "room walls"},
                            {stock, "stock length"}})
        if (on) out += (out.empty() ? "" : " and ") + std::string(what);
    return out.empty() ? "items" : out;
}

std::string listed(const std::vector<std::string>& names) {
    std::string out;
    for (size_t k = 0; k < names.size(); ++k)
        out += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
    return out;
}

}  // namespace

SupportProof prove_unsupportable(const Shelf& initial, const SnapParams& p) {
    SupportProof out;
    std::vector<Group> groups;
    int axis = -1;
    for (size_t i = 0; i < initial.planks.size(); ++i) {
        const Plank& pl = initial.planks[i];
        if (!pl.horizontal()) continue;
        if (axis >= 0 && pl.length_axis() != axis) return out;
        axis = pl.length_axis();
        groups.push_back(group_of(initial, int(i)));
    }
    out.applies = true;
    for (const Group& g : groups)
        for (int side : {-1, 1}) {
            std::vector<std::string> level, why;
            if (end_holdable(initial, groups, g, side, p, level, why)) continue;
            Scene sc = scene_of(initial, g, p);
            out.proven = true;
            out.plank = g.plank;
            out.side = side;
            out.items = item_names(initial, g.plank);
            out.blockers = why;
            for (const std::string& n : level) note(out.blockers, n);
            out.constraint = join_kinds(sc, why.empty() ? level : why);
            out.reason =
                std::string("no shelf exists with these planks and stock: the ") +
                (side > 0 ? "+" : "-") + axis_name(sc.a) + " end of the plank of " + out.items +
                " cannot be held: the plank can grow only as far as " + listed(level) +
                ", and every vertical under it within reach, and every plank it could "
                "stand on, runs into " +
                (why.empty() ? std::string("the floor (no room for a vertical)") : listed(why)) +
                " before reaching the floor or another item's plank";
            return out;
        }
    return out;
}

}  // namespace fab::shelf
