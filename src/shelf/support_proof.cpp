// The descending-chain condition of support_proof.h as a top-down sweep over free intervals.
#include "shelf/support_proof.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "shelf/support_model.h"
#include "shelf/synthesis.h"

namespace fab::shelf {

using namespace support_model;

namespace {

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

// Positions of the box's low side along a, within the room ([d0, d1 - T]), outside every
// interval of `cut`.
Intervals positions_outside(const Scene& sc, std::vector<std::pair<double, double>> cut) {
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

// Positions of the box's low side along a, within the room, where no obstacle active by
// `active(lo, hi)` (the obstacle's z-extent grown by the box) is in the way.
template <class Active>
Intervals free_positions(const Scene& sc, Active active) {
    std::vector<std::pair<double, double>> cut;
    for (const Obstacle& o : sc.obstacles)
        if (active(o.z0 - sc.h + kTol, o.z1 - kTol))
            cut.push_back({o.x0 - sc.T + kTol, o.x1 - kTol});
    return positions_outside(sc, std::move(cut));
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
    // Another item's plank whose top lies within a box height below min_vertical: a vertical
    // stands on it straight down (the sweep below starts a box height lower).
    for (const Terminal& t : terms) {
        if (t.z > zb - sc.minv + 1e-9 || t.z < z1 - 1e-9) continue;
        auto down_to = [&](double lo, double hi) { return lo < z_start && hi > t.z; };
        if (!intersect(intersect(reached, free_positions(sc, down_to)), t.at).empty()) return true;
    }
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

// A horizontal with slab [z0, z1] at the level of the item plank o (its slab contains o's).
bool at_level_of(const Scene& sc, const Obstacle& o, double z0, double z1) {
    return o.plank && std::abs(z1 - z0 - sc.T) < 0.5 && o.z0 >= z0 - 0.5 && o.z1 <= z1 + 0.5;
}

// Positions whose column crosses no obstacle over [z0, z1] (whole mm, shrunk obstacles).
Intervals column_free(const Scene& sc, int z0, int z1) {
    std::vector<std::pair<double, double>> cut;
    for (const Obstacle& o : sc.obstacles) {
        double b = std::ceil(o.z0 - 1e-6), t = std::floor(o.z1 + 1e-6);
        if (at_level_of(sc, o, z0, z1)) continue;
        if (std::min(t, double(z1)) - std::max(b, double(z0)) > 0.5)
            cut.push_back({o.x0 - sc.T + kTol, o.x1 - kTol});
    }
    return positions_outside(sc, std::move(cut));
}

Intervals unite(Intervals u, const Intervals& v) {
    u.insert(u.end(), v.begin(), v.end());
    std::sort(u.begin(), u.end());
    Intervals out;
    for (auto [l, r] : u) {
        if (!out.empty() && l <= out.back().second + 1e-9)
            out.back().second = std::max(out.back().second, r);
        else
            out.push_back({l, r});
    }
    return out;
}

bool bands_meet(const Group& u, const Group& v) {
    return std::max(u.c_lo, v.c_lo) <= std::min(u.c_hi, v.c_hi) + 1e-9;
}

// The grounding tables met so far, by the obstacles of their scene.
using GroundingCache = std::vector<std::pair<std::string, Grounding>>;

const Grounding& grounding_for(const Scene& sc, int top, GroundingCache& cache) {
    std::string key = std::to_string(top);
    for (const Obstacle& o : sc.obstacles) key += "|" + o.name;
    for (const auto& [k, g] : cache)
        if (k == key) return g;
    cache.push_back({key, grounding_of(sc, top)});
    return cache.back().second;
}

// The scene of g's band with the planks under the items as obstacles too (issue 26): every shelf
// has one under each group of items, at their bottom and covering them along a, and across the
// width at least over the core that every position of it covers; where that core meets g's, the
// plank is in the way of every chain in g's band, but for a horizontal at its very level (the
// plank itself, or one merged with it); the top-down chain and the table still stand on them.
Scene with_planks(Scene sc, const Shelf& s, const Group& g, const std::vector<Group>& groups) {
    const double W = s.plank.width, lo = g.c_hi - W / 2, hi = g.c_lo + W / 2;
    for (const Group& o : groups) {
        if (std::min(o.c_lo + W / 2, hi) - std::max(o.c_hi - W / 2, lo) <= kTol) continue;
        sc.obstacles.push_back({o.lo_a, o.hi_a, o.z - sc.T, o.z,
                                "the plank of " + item_names(s, o.plank), "items", true});
    }
    return sc;
}

// The obstacles under the reach of an end: what its grounded verticals would have to pass.
void note_below(const Scene& sc, const Intervals& start, double zb, std::vector<std::string>& why) {
    for (const Obstacle& o : sc.obstacles)
        if (o.z0 < zb && o.x1 > start[0].first && o.x0 < start[0].second + sc.T) note(why, o.name);
}

// The end on `side` of g's plank held by a merge with another item's plank at its level within
// reach; `start` gets the reach of the end's vertical (within max_overhang of the end, the end
// anywhere the plank can reach).
bool held_by_merge(const Scene& sc, const Group& g, int side, const std::vector<Group>& groups,
                   Intervals& start) {
    auto [L, R] = clear_extent(sc, g.z - sc.T, g.lo_a, g.hi_a, nullptr);
    bool held = false;
    for (const Group& o : groups)
        if (o.plank != g.plank && bands_meet(g, o) && std::abs(o.z - g.z) < 1e-6)
            held = held || (side > 0 ? o.lo_a >= g.hi_a - kTol && o.lo_a <= R + kTol
                                     : o.hi_a <= g.lo_a + kTol && o.hi_a >= L - kTol);
    start = side > 0 ? Intervals{{std::max(L, g.hi_a - sc.T - sc.overhang), R - sc.T}}
                     : Intervals{{L, std::min(R - sc.T, g.lo_a + sc.overhang)}};
    return held;
}

// The descending chain of the header (top down, to the floor or any other item's plank);
// `start` gets the reach of the end's vertical.
bool descends_chain(const Scene& sc, const Group& g, int side, const std::vector<Group>& groups,
                    std::vector<std::string>& level, std::vector<std::string>& why,
                    Intervals& start) {
    const double T = sc.T, zb = g.z - T;
    clear_extent(sc, zb, g.lo_a, g.hi_a, &level);
    const bool held = held_by_merge(sc, g, side, groups, start);
    std::vector<Terminal> terms;
    for (const Group& o : groups) {
        if (o.plank == g.plank || !bands_meet(g, o) || std::abs(o.z - g.z) < 1e-6) continue;
        auto [l, r] = clear_extent(sc, o.z - T, o.lo_a, o.hi_a, nullptr);
        if (r - l >= T) terms.push_back({o.z, {{l, r - T}}});
    }
    if (start[0].first > start[0].second) return false;
    if (held) return true;
    return descends(sc, zb, start, terms, why);
}

// `chain`: the top-down chain first. Not with grown planks, where the grounding table is the
// stronger condition (rerun there while the chain still missed short verticals onto other items'
// planks, it refuted seeds 116 and 165).
bool end_holdable(const Shelf& s, const std::vector<Group>& groups, const Group& g, int side,
                  const SnapParams& p, std::vector<std::string>& level,
                  std::vector<std::string>& why, GroundingCache* cache, int top,
                  bool chain = true) {
    const Scene sc = with_planks(scene_of(s, g, p), s, g, groups);
    Intervals start;
    if (chain && !descends_chain(sc, g, side, groups, level, why, start)) return false;
    if (!chain) {
        clear_extent(sc, g.z - sc.T, g.lo_a, g.hi_a, &level);
        if (held_by_merge(sc, g, side, groups, start)) return true;
    }
    if (!cache) return true;
    int zb = int(std::floor(g.z - sc.T + 1e-6));
    if (zb < 0 || start.empty() || start[0].first > start[0].second) return true;
    const Grounding& gr = grounding_for(sc, top, *cache);
    if (!intersect(gr.up[size_t(zb)], start).empty()) return true;
    why.clear();
    note_below(sc, start, g.z - sc.T, why);
    return false;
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

namespace {

// The proof's record and sentence for the failed end (side) of group g.
SupportProof failed_end(const Shelf& initial, const Group& g, int side, const SnapParams& p,
                        const std::vector<std::string>& level, const std::vector<std::string>& why,
                        bool grounding) {
    Scene sc = scene_of(initial, g, p);
    SupportProof out;
    out.applies = out.proven = true;
    out.plank = g.plank;
    out.side = side;
    out.items = item_names(initial, g.plank);
    out.blockers = why;
    for (const std::string& n : level) note(out.blockers, n);
    out.constraint = join_kinds(sc, why.empty() ? level : why);
    out.reason = std::string("no shelf exists with these planks and stock: the ") +
                 (side > 0 ? "+" : "-") + axis_name(sc.a) + " end of the plank of " + out.items +
                 " cannot be held: ";
    if (grounding)
        out.reason += "no vertical within reach of it (the plank growing as far as " +
                      listed(level) +
                      ") stands, min_vertical or more down, on the floor or on a plank whose own "
                      "two verticals stand so (a plank reaching at most max_overhang past them); "
                      "every way down runs into " +
                      (why.empty() ? std::string("the floor") : listed(why));
    else
        out.reason +=
            "the plank can grow only as far as " + listed(level) +
            ", and every vertical under it within reach, and every plank it could "
            "stand on, runs into " +
            (why.empty() ? std::string("the floor (no room for a vertical)") : listed(why)) +
            " before reaching the floor or another item's plank";
    return out;
}

// The two ends of a plank rest on two verticals of their own, at least T apart (a merged plank's
// too: it lies within the clear extent at its level and covers its items), each within reach of
// its end and grounded at the plank's bottom. False when the grounded positions within reach of
// the two ends leave no such pair; `both` gets their span.
bool ends_apart(const Shelf& s, const std::vector<Group>& groups, const Group& g,
                const SnapParams& p, GroundingCache& cache, int top, Intervals& both) {
    const Scene sc = with_planks(scene_of(s, g, p), s, g, groups);
    int zb = int(std::floor(g.z - sc.T + 1e-6));
    if (zb < 0) return true;
    const Grounding& gr = grounding_for(sc, top, cache);
    Intervals at[2];
    for (int k = 0; k < 2; ++k) {
        std::vector<std::string> level, why;
        Intervals start;
        descends_chain(sc, g, k == 0 ? -1 : 1, groups, level, why, start);
        if (start.empty() || start[0].first > start[0].second) return true;
        at[k] = intersect(gr.up[size_t(zb)], start);
        if (at[k].empty()) return true;  // (the end's own check names it)
    }
    both = {{at[0].front().first, std::max(at[0].back().second, at[1].back().second)}};
    return at[1].back().second - at[0].front().first >= sc.T - kTol;
}

// The proof's record and sentence for a plank whose two ends cannot rest on verticals apart.
SupportProof failed_pair(const Shelf& initial, const std::vector<Group>& groups, const Group& g,
                         const SnapParams& p, const Intervals& both) {
    Scene sc = scene_of(initial, g, p);
    SupportProof out;
    out.applies = out.proven = true;
    out.plank = g.plank;
    out.items = item_names(initial, g.plank);
    note_below(with_planks(sc, initial, g, groups), both, g.z - sc.T, out.blockers);
    std::vector<std::string> level;
    clear_extent(sc, g.z - sc.T, g.lo_a, g.hi_a, &level);
    for (const std::string& n : level) note(out.blockers, n);
    out.constraint = join_kinds(sc, out.blockers);
    char span[96];
    std::snprintf(span, sizeof span, "%.0f-%.0f mm along %s", both[0].first, both[0].second + sc.T,
                  axis_name(sc.a));
    out.reason = "no shelf exists with these planks and stock: the plank of " + out.items +
                 " cannot be held: its two ends need two verticals side by side, and every "
                 "vertical within reach of them that stands, min_vertical or more down, on the "
                 "floor or on a plank whose own two verticals stand so, lies within " +
                 std::string(span) + ", too narrow for two; every other way down runs into " +
                 listed(out.blockers);
    return out;
}

}  // namespace

namespace support_model {

// The longest extent along a of a plank at slab (z0, z0 + T) that contains [lo, hi] and is
// clear, within the stock length; the obstacles and walls that end it go to `why`.
std::pair<double, double> clear_extent(const Scene& sc, double z0, double lo, double hi,
                                       std::vector<std::string>* why) {
    double L = std::max(sc.d0, hi - sc.stock), R = std::min(sc.d1, lo + sc.stock);
    const Obstacle *left = nullptr, *right = nullptr;
    for (const Obstacle& o : sc.obstacles) {
        if (std::min(o.z1, z0 + sc.T) - std::max(o.z0, z0) <= kTol) continue;
        if (at_level_of(sc, o, z0, z0 + sc.T)) continue;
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

Intervals intersect(const Intervals& u, const Intervals& v) {
    Intervals out;
    for (size_t i = 0, j = 0; i < u.size() && j < v.size();) {
        double l = std::max(u[i].first, v[j].first), r = std::min(u[i].second, v[j].second);
        if (l <= r) out.push_back({l, r});
        (u[i].second < v[j].second ? i : j)++;
    }
    return out;
}

// Free extents (not positions) of a horizontal slab over [z0, z1].
Intervals slab_extents(const Scene& sc, int z0, int z1) {
    Intervals pos = column_free(sc, z0, z1);
    for (auto& [l, r] : pos) r += sc.T;
    return pos;
}

namespace {

// Standing room on horizontals whose slab leaves the vertical positions `slab` free, held by the
// grounded verticals g.
Intervals standing_room_on(const Scene& sc, const Intervals& slab, const Intervals& g) {
    Intervals out;
    for (auto [fl, r0] : slab) {
        const double fr = r0 + sc.T;  // the free extent
        Intervals in = intersect(g, {{fl, fr - sc.T}});
        // Each end rests on a vertical of its own, side by side at least T apart.
        if (in.empty() || in.back().second - in.front().first < sc.T - kTol) continue;
        double l = std::max(fl, in.front().first - sc.overhang);
        double r = std::min(fr - sc.T, in.back().second + sc.overhang);
        if (l <= r) out.push_back({l, r});
    }
    return out;
}

// The columns clear over unit levels: band[z] over [z, z + 1] for z < top. An obstacle (whole
// mm, shrunk to [b, t]) cuts them for b <= z < t, so the band changes only at some b or t;
// run[z] is the first level of the run of equal bands z is in.
void fill_bands(const Scene& sc, int top, std::vector<Intervals>& band, std::vector<int>& run) {
    std::vector<char> change(size_t(top) + 1, 0);
    change[0] = 1;
    for (const Obstacle& o : sc.obstacles)
        for (double z : {std::ceil(o.z0 - 1e-6), std::floor(o.z1 + 1e-6)})
            if (z > 0 && z < top) change[size_t(z)] = 1;
    band.assign(size_t(top) + 1, {});
    run.assign(size_t(top) + 1, 0);
    for (int z = 0; z < top; ++z) {
        const bool fresh = change[size_t(z)];
        band[size_t(z)] = fresh ? column_free(sc, z, z + 1) : band[size_t(z - 1)];
        run[size_t(z)] = fresh ? z : run[size_t(z - 1)];
    }
}

// The positions clear over [z0, z1]: the bands of the runs the levels z0 .. z1 - 1 meet.
Intervals clear_over(const std::vector<Intervals>& band, const std::vector<int>& run, int z0,
                     int z1, Intervals u) {
    for (int k = z1 - 1; k >= z0 && !u.empty(); k = run[size_t(k)] - 1)
        u = intersect(u, band[size_t(k)]);
    return u;
}

}  // namespace

// Standing room on horizontals with top at z (bottom z - T) held by the grounded verticals g.
Intervals standing_room(const Scene& sc, int z, const Intervals& g) {
    if (g.empty()) return {};
    return standing_room_on(sc, column_free(sc, z - int(sc.T), z), g);
}

// `exact`: verticals min_vertical or more (the builder's table, on whole-mm walls), otherwise one
// mm less (the proof's rounding in the shelf's favour). `platforms` stand as held horizontals.
Grounding grounding_of(const Scene& sc, int top, bool exact,
                       const std::vector<Platform>& platforms) {
    Grounding g;
    g.top = top;
    g.up.assign(size_t(top) + 1, {});
    const int m = std::max(1, int(std::floor(sc.minv + 1e-9)) - (exact ? 0 : 1)),
              T = int(std::lround(sc.T));
    std::vector<int> run;
    fill_bands(sc, top, g.band, run);
    const std::vector<Intervals>& band = g.band;
    const Intervals room = {{sc.d0, sc.d1 - sc.T}};
    // Levels where a horizontal may lie at an item plank's level: its slab computed afresh there
    // (the bands see the plank as in the way).
    std::vector<char> plank_level(size_t(top) + 1, 0);
    for (const Obstacle& o : sc.obstacles)
        for (int z = std::max(0, int(std::floor(o.z1 - 0.5)));
             o.plank && z <= top && z <= o.z0 + sc.T + 0.5; ++z)
            plank_level[size_t(z)] |= char(at_level_of(sc, o, z - sc.T, z));
    std::vector<std::vector<const Platform*>> platforms_at(size_t(top) + 1);
    for (const Platform& pf : platforms)
        if (pf.z >= 1 && pf.z <= top && pf.x1 - pf.x0 >= sc.T)
            platforms_at[size_t(pf.z)].push_back(&pf);
    // rise[z]: a vertical can stand at some level <= z and reach z.
    std::vector<Intervals> rise(size_t(top) + 1);
    rise[0] = room;
    for (int z = 1; z <= top; ++z) {
        Intervals r = intersect(rise[size_t(z - 1)], band[size_t(z - 1)]);
        const Intervals& held = z >= T + m ? g.up[size_t(z - T)] : Intervals{};
        if (!held.empty())
            r = unite(
                r, standing_room_on(sc,
                                    plank_level[size_t(z)] ? column_free(sc, z - T, z)
                                                           : clear_over(band, run, z - T, z, room),
                                    held));
        for (const Platform* pf : platforms_at[size_t(z)]) r = unite(r, {{pf->x0, pf->x1 - sc.T}});
        rise[size_t(z)] = r;
        if (z >= m) g.up[size_t(z)] = clear_over(band, run, z - m, z, rise[size_t(z - m)]);
    }
    return g;
}

}  // namespace support_model

namespace {

// The chain condition of every end (first pass only: growing cannot make it fail where the
// grounding did not), then grounding, then the two ends apart.
SupportProof check_ends(const Shelf& initial, const std::vector<Group>& groups, const SnapParams& p,
                        GroundingCache& cache, int top, bool chains) {
    for (GroundingCache* ground : {static_cast<GroundingCache*>(nullptr), &cache}) {
        if (!ground && !chains) continue;
        for (const Group& g : groups)
            for (int side : {-1, 1}) {
                std::vector<std::string> level, why;
                if (!end_holdable(initial, groups, g, side, p, level, why, ground, top, chains))
                    return failed_end(initial, g, side, p, level, why, ground != nullptr);
            }
    }
    for (const Group& g : groups) {
        Intervals both;
        if (!ends_apart(initial, groups, g, p, cache, top, both))
            return failed_pair(initial, groups, g, p, both);
    }
    SupportProof none;
    none.applies = true;
    return none;
}

// A proof that saw grown planks says which of those in its way grew, and how far.
SupportProof note_grown(const Shelf& s, const std::vector<Group>& before,
                        const std::vector<Group>& after, SupportProof proof) {
    for (size_t k = 0; k < after.size(); ++k) {
        const Group &g0 = before[k], &g = after[k];
        const std::string name = "the plank of " + item_names(s, g.plank);
        if (g.lo_a == g0.lo_a && g.hi_a == g0.hi_a) continue;
        if (std::find(proof.blockers.begin(), proof.blockers.end(), name) == proof.blockers.end())
            continue;
        char span[64];
        std::snprintf(span, sizeof span, "%.0f-%.0f mm", g.lo_a, g.hi_a);
        proof.reason += "; " + name + " covers at least " + span + " along " +
                        axis_name(s.planks[size_t(g.plank)].length_axis()) +
                        " in every shelf, to rest on the only verticals that can hold its ends";
    }
    return proof;
}

// Every shelf rests the end of g's plank on a vertical at a grounded position within its reach
// (unless a merge holds it): the plank reaches at least over the one nearest its items, so where
// they all lie past the items' extent, the plank's mandatory extent grows to it (issue 26, seed
// 575: i17's plank 24 mm over a radiator must reach past the radiator's end, under i11's plank,
// whose end then has no way down). Sound as the grounding is: the table holds every position
// a shelf's vertical can take. True when some plank grew.
bool grow_to_grounded(const Shelf& s, std::vector<Group>& groups, const SnapParams& p,
                      GroundingCache& cache, int top) {
    bool grew = false;
    for (Group& g : groups) {
        const Scene sc = with_planks(scene_of(s, g, p), s, g, groups);
        const int zb = int(std::floor(g.z - sc.T + 1e-6));
        if (zb < 0) continue;
        for (int side : {-1, 1}) {
            Intervals start;
            if (held_by_merge(sc, g, side, groups, start)) continue;
            if (start.empty() || start[0].first > start[0].second) continue;
            const Intervals at = intersect(grounding_for(sc, top, cache).up[size_t(zb)], start);
            if (at.empty()) continue;
            if (side < 0 && at.back().second < g.lo_a - kTol)
                g.lo_a = at.back().second, grew = true;
            if (side > 0 && at.front().first + sc.T > g.hi_a + kTol)
                g.hi_a = at.front().first + sc.T, grew = true;
        }
    }
    return grew;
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
    // The chain condition first (its sentence names what closes the end in), then grounding.
    GroundingCache cache;
    int top = 0;
    for (const Group& g : groups)
        top = std::max(top, int(std::floor(g.z - initial.plank.thickness + 1e-6)));
    // Then again with each plank grown to the grounded verticals its ends must rest on, while
    // that grows some plank (each pass sees the others grown).
    const std::vector<Group> as_laid = groups;
    for (int pass = 0; pass < kGrowthPasses; ++pass) {
        SupportProof proof = check_ends(initial, groups, p, cache, top, pass == 0);
        if (proof.proven) return note_grown(initial, as_laid, groups, proof);
        if (!grow_to_grounded(initial, groups, p, cache, top)) break;
        cache.clear();  // the tables saw the planks at their old extents
    }
    return out;
}

}  // namespace fab::shelf
