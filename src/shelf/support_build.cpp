// The shelf the grounding table promises (support_proof.h's build_from_grounding).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <utility>

#include "shelf/support_model.h"
#include "shelf/support_proof.h"
#include "shelf/synthesis.h"

namespace fab::shelf {

using namespace support_model;

namespace {

struct BuildOptions {
    bool both_ends_first = false;  // try each end's chain first (hold_item_plank)
    // Stand a vertical on a plank grown under it before laying a bridge for it: lighter, but the
    // grown plank takes room other chains may need, so both orders are tried.
    bool grow_first = false;
};

// The shelf the grounding table promises, built member by member, the items' planks in a given
// order (each one is standing room from the start: it is held later, or the build fails): each
// end of an item's plank gets a vertical at a grounded position within its reach; a vertical
// reaches the floor, stands on a plank (built or to be built), or stands on a new bridge whose
// own two verticals are built the same way, or stands on a plank (an item's or a bridge) grown
// under it, within its clear extent, the stock length and max_overhang past its own verticals
// (issue 26: a vertical beside a window that only a plank grown sideways can carry). After every
// member the table is computed again with what is built as obstacles, so the members never cut
// into each other; whole-mm walls make the table exact (min_vertical, no rounding). Every plank
// is laid in one band across the wall.
class TableBuilder {
  public:
    TableBuilder(const Shelf& initial, const SnapParams& p, double centre,
                 const std::function<bool(long)>& stop, int& tables, BuildOptions options)
        : s_(initial), p_(p), c_(centre), stop_(stop), tables_(tables), options_(options) {
        out_ = initial;
        for (Plank& pl : out_.planks) pl.center[pl.width_axis] = c_;
        const Plank& first = out_.planks.front();
        a_ = first.length_axis();
        b_ = first.width_axis;
        T_ = s_.plank.thickness;
        base_.a = a_;
        base_.T = T_;
        base_.h = std::min(T_, p.min_vertical);
        base_.minv = p.min_vertical;
        base_.overhang = p.max_overhang;
        base_.stock = s_.stock.length;
        if (s_.has_room) base_.d0 = s_.room.min[a_], base_.d1 = s_.room.max[a_];
        const double lo_b = c_ - s_.plank.width / 2, hi_b = c_ + s_.plank.width / 2;
        auto add = [&](const Box& o, const std::string& name) {
            if (std::min(o.max[b_], hi_b) - std::max(o.min[b_], lo_b) <= kTol) return;
            base_.obstacles.push_back({o.min[a_], o.max[a_], o.min.z, o.max.z, name, "items"});
        };
        for (const Item& it : s_.items) add(it.box, it.name);
        for (const Zone& z : s_.avoid) add(z.box, z.name);
        for (size_t i = 0; i < out_.planks.size(); ++i) {
            const Plank& pl = out_.planks[i];
            add(plank_box(pl, s_.plank), "plank " + std::to_string(i));
            // Standing room on it before it is built: it will be held (or the build fails).
            platforms_.push_back({pl.center[a_] - pl.length / 2, pl.center[a_] + pl.length / 2,
                                  int(std::lround(pl.center.z + T_ / 2)), int(i)});
        }
    }

    // The item planks held in `order`; false with failed() the plank it could not hold.
    bool build(const std::vector<int>& order, Shelf& result) {
        for (int i : order)
            if (!hold_item_plank(i)) {
                failed_ = i;
                return false;
            }
        result = std::move(out_);
        return true;
    }
    int failed() const { return failed_; }
    // The budget (or the count of tables) ran out rather than the builder.
    bool stopped() const { return stopped_; }

  private:
    const Shelf& s_;
    SnapParams p_;
    double c_;
    int a_ = 0, b_ = 1;
    double T_ = 18;
    Scene base_;  // items, zones and every plank laid so far (item planks at their start)
    std::vector<Platform> platforms_;
    Shelf out_;

    const std::function<bool(long)>& stop_;
    int& tables_;  // tables computed by every build: it gives up past kMaxGroundingTables
    BuildOptions options_;
    int failed_ = -1;
    bool stopped_ = false;

    Grounding table(int top) {
        if (stopped_) return {};
        const long cells = long(top) * long(base_.obstacles.size() + platforms_.size() + 1);
        if (++tables_ > kMaxGroundingTables || (stop_ && stop_(cells))) {
            stopped_ = true;
            return {};
        }
        return grounding_of(base_, top, true, reach_of_platforms());
    }

    // The extent plank i may grow to: clear at its level (of everything but itself), within the
    // stock length and, once it rests on its verticals, at most max_overhang past them.
    std::pair<double, double> growable(int i) const {
        const Plank& pl = out_.planks[size_t(i)];
        const double lo = pl.center[a_] - pl.length / 2, hi = lo + pl.length,
                     z0 = pl.center.z - T_ / 2;
        double L = std::max(base_.d0, hi - s_.stock.length),
               R = std::min(base_.d1, lo + s_.stock.length);
        const std::string self = "plank " + std::to_string(i);
        for (const Obstacle& o : base_.obstacles) {
            if (std::min(o.z1, z0 + T_) - std::max(o.z0, z0) <= kTol || o.name == self) continue;
            if (o.x1 <= lo + kTol)
                L = std::max(L, o.x1);
            else if (o.x0 >= hi - kTol)
                R = std::min(R, o.x0);
            else
                return {lo, hi};
        }
        for (const Joint& j : out_.joints) {
            if (j.kind != JointKind::Rest || j.upper != i) continue;
            const double xv = out_.planks[size_t(j.lower)].center[a_] - T_ / 2;
            if (j.side < 0) L = std::max(L, xv - p_.max_overhang);
            if (j.side > 0) R = std::min(R, xv + T_ + p_.max_overhang);
        }
        return {std::min(L, lo), std::max(R, hi)};
    }

    // Standing room on every platform as far as its plank may grow (the table's view: a vertical
    // may stand where growing a plank under it gives room, issue 26's seed 52).
    std::vector<Platform> reach_of_platforms() const {
        std::vector<Platform> out = platforms_;
        for (Platform& pf : out) std::tie(pf.x0, pf.x1) = growable(pf.plank);
        return out;
    }

    // Plank i grown to cover [x, x + T]: its box, platforms and rest overhangs follow.
    void grow(int i, double x) {
        Plank& pl = out_.planks[size_t(i)];
        const double lo = std::min(pl.center[a_] - pl.length / 2, x),
                     hi = std::max(pl.center[a_] + pl.length / 2, x + T_);
        pl.center[a_] = (lo + hi) / 2;
        pl.length = hi - lo;
        lay(pl, i);
        for (Platform& pf : platforms_)
            if (pf.plank == i) pf.x0 = lo, pf.x1 = hi;
        for (Joint& j : out_.joints) {
            if (j.kind != JointKind::Rest || j.upper != i) continue;
            const double xv = out_.planks[size_t(j.lower)].center[a_] - T_ / 2;
            j.overhang = j.side < 0 ? xv - lo : hi - (xv + T_);
        }
    }

    void lay(const Plank& pl, int index) {
        Box b = plank_box(pl, s_.plank);
        std::string name = "plank " + std::to_string(index);
        for (Obstacle& o : base_.obstacles)
            if (o.name == name) {
                o = {b.min[a_], b.max[a_], b.min.z, b.max.z, name, "items"};
                return;
            }
        base_.obstacles.push_back({b.min[a_], b.max[a_], b.min.z, b.max.z, name, "items"});
    }

    int add_plank(Plank pl) {
        pl.center[b_] = c_;
        pl.id = int(out_.planks.size());
        out_.planks.push_back(pl);
        lay(pl, pl.id);
        return pl.id;
    }

    Plank vertical_at(double x, double z0, double z1) const {
        Plank v;
        v.orientation = Orientation::Vertical;
        v.width_axis = b_;
        v.center[a_] = x + T_ / 2;
        v.center[b_] = c_;
        v.center.z = (z0 + z1) / 2;
        v.length = z1 - z0;
        return v;
    }

    static bool contains(const Intervals& u, double x) {
        for (auto [l, r] : u)
            if (x >= l - 1e-9 && x <= r + 1e-9) return true;
        return false;
    }

    // The whole-mm points of an interval (its ends pulled in: the table's intervals end a
    // tolerance into the obstacles they avoid).
    static bool whole(double l, double r, double& il, double& ir) {
        il = std::ceil(l - 1e-6), ir = std::floor(r + 1e-6);
        return il <= ir;
    }

    // The whole-mm point of `u` nearest to `goal` (false when there is none).
    static bool nearest(const Intervals& u, double goal, double& x) {
        double best = 1e300, il = 0, ir = 0;
        for (auto [l, r] : u) {
            if (!whole(l, r, il, ir)) continue;
            double c = std::clamp(std::round(goal), il, ir);
            if (std::abs(c - goal) < best) best = std::abs(c - goal), x = c;
        }
        return best < 1e299;
    }

    // A vertical at x (low side along a) with its top at `top`, and what it stands on; its index.
    int column(double x, int top) {
        Grounding g = table(top);
        if (g.up.empty() || !contains(g.up[size_t(top)], x)) return -1;
        int k = top;
        while (k > 0 && contains(g.band[size_t(k - 1)], x)) --k;
        const int m = int(std::floor(p_.min_vertical + 1e-9));
        if (k == 0) return stand(x, 0, top, -1);
        for (int zs = top - m; zs >= k; --zs)
            for (const Platform& pf : platforms_)
                if (pf.z == zs && x >= pf.x0 - 1e-9 && x + T_ <= pf.x1 + 1e-9)
                    return stand(x, zs, top, pf.plank);
        if (options_.grow_first) {
            int v = on_grown_platform(x, k, top, m);
            if (v >= 0) return v;
        }
        // Bridges only where the table offers standing room for x, the lowest few first (just
        // over what stops the column).
        for (int zs = std::max(k, int(T_) + m), tries = 0; zs <= top - m && tries < 3; ++zs) {
            if (!contains(standing_room(base_, zs, g.up[size_t(zs) - size_t(T_)]), x)) continue;
            ++tries;
            int v = on_bridge(x, zs, top, g);
            if (v >= 0) return v;
        }
        return options_.grow_first ? -1 : on_grown_platform(x, k, top, m);
    }

    // A platform between k and top - m whose plank can grow under x (the highest first): grown,
    // and the vertical on it; its column down to there must be clear.
    int on_grown_platform(double x, int k, int top, int m) {
        for (int zs = top - m; zs >= k; --zs)
            for (size_t n = 0; n < platforms_.size(); ++n) {
                const Platform pf = platforms_[n];
                if (pf.z != zs) continue;
                auto [L, R] = growable(pf.plank);
                if (x < L - 1e-9 || x + T_ > R + 1e-9) continue;
                grow(pf.plank, x);
                return stand(x, zs, top, pf.plank);
            }
        return -1;
    }

    int stand(double x, int z0, int top, int lower) {
        int v = add_plank(vertical_at(x, z0, top));
        out_.joints.push_back({JointKind::Stand, v, lower, 0});
        return v;
    }

    // A bridge with top at zs under the vertical at x: its two verticals grounded, then x on it.
    // The pair of verticals: one each side of x, both left of it, or both right of it.
    int on_bridge(double x, int zs, int top, const Grounding& g) {
        const int zb = zs - int(T_);
        Intervals slab;
        for (auto [fl, fr] : slab_extents(base_, zb, zs))
            if (x >= fl - 1e-9 && x + T_ <= fr + 1e-9) slab = {{fl, fr}};
        if (slab.empty()) return -1;
        const double fl = slab[0].first, fr = slab[0].second;
        const Intervals& up = g.up[size_t(zb)];
        for (int kind = 0; kind < 3; ++kind) {
            double vl = 0, vr = 0;
            if (!pick_pair(up, kind, x, fl, fr, vl, vr)) continue;
            int v = bridge_on(x, zs, top, vl, vr, kind, fl, fr);
            if (v >= 0) return v;
        }
        return -1;
    }

    // kind 0: vl at or left of x, vr right of vl; 1: both left of x; 2: both right of x.
    bool pick_pair(const Intervals& up, int kind, double x, double fl, double fr, double& vl,
                   double& vr) const {
        const double ov = p_.max_overhang;
        if (kind == 0)  // x between the two: the bridge's ends need not overhang, any span
            return nearest(intersect(up, {{fl, x}}), x, vl) && pick_right(up, kind, x, fr, vl, vr);
        if (kind == 1)
            return nearest(intersect(up, {{std::max(fl, x - ov), x}}), x, vr) &&
                   nearest(intersect(up, {{fl, vr - T_}}), vr - T_, vl);
        return nearest(intersect(up, {{x, std::min(fr - T_, x + ov)}}), x, vl) &&
               pick_right(up, kind, x, fr, vl, vr);
    }

    bool pick_right(const Intervals& up, int kind, double x, double fr, double vl,
                    double& vr) const {
        if (kind == 1)
            return nearest(intersect(up, {{std::max(vl + T_, x - p_.max_overhang), x}}), x, vr);
        return nearest(intersect(up, {{vl + T_, fr - T_}}), std::max(vl + T_, x), vr);
    }

    int bridge_on(double x, int zs, int top, double vl, double vr, int kind, double fl, double fr) {
        const int zb = zs - int(T_);
        const double ov = p_.max_overhang;
        const Snapshot before = snapshot();  // the verticals may grow planks under them
        auto undo = [&] {
            restore(before);
            return -1;
        };
        int left = column(vl, zb);
        if (left < 0) return undo();
        Grounding after = table(zb);
        if (after.up.empty()) return undo();
        if (!contains(after.up[size_t(zb)], vr) &&
            !pick_right(after.up[size_t(zb)], kind, x, fr, vl, vr))
            return undo();
        double bl = std::min(x, vl), br = std::max(x + T_, vr + T_);
        if (br - bl < p_.min_bridge) br = std::min(fr, bl + p_.min_bridge);
        if (br - bl < p_.min_bridge) bl = std::max(fl, br - p_.min_bridge);
        if (vl - bl > ov || br - (vr + T_) > ov || br - bl > s_.stock.length ||
            br - bl < p_.min_bridge - 1e-9)
            return undo();
        int right = column(vr, zb);
        if (right < 0) return undo();
        Plank br_plank = out_.planks.front();
        br_plank.center = {};
        br_plank.center[a_] = (bl + br) / 2;
        br_plank.center.z = zs - T_ / 2;
        br_plank.length = br - bl;
        int bridge = add_plank(br_plank);
        rest_on(bridge, bl, br, left, vl, right, vr);
        platforms_.push_back({bl, br, zs, bridge});
        return stand(x, zs, top, bridge);
    }

    // Points of u to try for a vertical, nearest to `goal` first, then the ends of u's intervals.
    static std::vector<double> candidates(const Intervals& u, double goal, size_t most) {
        std::vector<double> out;
        double x = 0;
        if (nearest(u, goal, x)) out.push_back(x);
        double il = 0, ir = 0;
        for (auto [l, r] : u)
            if (whole(l, r, il, ir))
                for (double c : {il, ir})
                    if (out.size() < most && std::find(out.begin(), out.end(), c) == out.end())
                        out.push_back(c);
        return out;
    }

    struct Snapshot {
        Shelf out;
        Scene base;
        std::vector<Platform> platforms;
    };
    Snapshot snapshot() const { return {out_, base_, platforms_}; }
    void restore(const Snapshot& k) {
        out_ = k.out;
        base_ = k.base;
        platforms_ = k.platforms;
    }

    // An item plank to hold: its extent (lo, hi) at the start, the clear extent (L, R) at its
    // level, its bottom.
    struct ItemPlank {
        int i;
        double lo, hi, L, R;
        int zb;
    };

    // Both ends of item plank i: verticals within reach, the plank grown over them; the -x end's
    // chain first, then (with both_ends_first) the +x end's first: the chain built first may
    // take the only way down of the other one.
    bool hold_item_plank(int i) {
        const Plank pl0 = out_.planks[size_t(i)];
        const double lo0 = pl0.center[a_] - pl0.length / 2, hi0 = pl0.center[a_] + pl0.length / 2;
        const int zb = int(std::lround(pl0.center.z - T_ / 2));
        std::erase_if(base_.obstacles,
                      [&](const Obstacle& o) { return o.name == "plank " + std::to_string(i); });
        auto [L, R] = clear_extent(base_, zb, lo0, hi0, nullptr);
        Grounding g = table(zb);
        if (g.up.empty()) return false;
        const ItemPlank e{i, lo0, hi0, L, R, zb};
        return hold_ends(e, g, -1) || (options_.both_ends_first && hold_ends(e, g, +1));
    }

    // The end on side `first` on a grounded column within reach, then the other end; every
    // member of a failed try taken back.
    bool hold_ends(const ItemPlank& e, const Grounding& g, int first) {
        const double ov = p_.max_overhang;
        // Where the vertical under end `side` may stand, the other end's vertical at `other`.
        auto reach = [&](int side, double other) -> Intervals {
            if (side < 0) return {{e.L, std::min({e.R - T_, e.lo + ov, other - T_})}};
            return {{std::max({e.L, e.hi - T_ - ov, other + T_}), e.R - T_}};
        };
        auto goal = [&](int side) { return side < 0 ? e.lo : e.hi - T_; };
        const Snapshot start = snapshot();
        const Intervals& up = g.up[size_t(e.zb)];
        for (double x1 : candidates(intersect(up, reach(first, -first * 1e300)), goal(first), 6)) {
            int v1 = column(x1, e.zb);
            Grounding h = v1 < 0 ? Grounding{} : table(e.zb);
            if (!h.up.empty())
                for (double x2 : candidates(intersect(h.up[size_t(e.zb)], reach(-first, x1)),
                                            goal(-first), 6)) {
                    const Snapshot mid = snapshot();
                    int v2 = column(x2, e.zb);
                    if (v2 >= 0 && (first < 0 ? finish_item_plank(e, x1, x2, v1, v2)
                                              : finish_item_plank(e, x2, x1, v2, v1)))
                        return true;
                    restore(mid);
                }
            restore(start);
        }
        return false;
    }

    // Horizontal `plank` (from lo to hi) resting on the verticals `left` at xl and `right` at xr
    // (their low sides), each end overhanging past its vertical.
    void rest_on(int plank, double lo, double hi, int left, double xl, int right, double xr) {
        Joint lj{JointKind::Rest, plank, left, -1};
        lj.overhang = xl - lo;
        Joint rj{JointKind::Rest, plank, right, +1};
        rj.overhang = hi - (xr + T_);
        out_.joints.push_back(lj);
        out_.joints.push_back(rj);
    }

    bool finish_item_plank(const ItemPlank& e, double xl, double xr, int left, int right) {
        const int i = e.i, ztop = e.zb + int(T_);
        Plank& pl = out_.planks[size_t(i)];
        double lo1 = std::min(e.lo, xl), hi1 = std::max(e.hi, xr + T_);
        if (hi1 - lo1 > s_.stock.length) return false;
        pl.center[a_] = (lo1 + hi1) / 2;
        pl.length = hi1 - lo1;
        rest_on(i, lo1, hi1, left, xl, right, xr);
        lay(pl, i);
        platforms_.push_back({lo1, hi1, ztop, i});
        return true;
    }
};

}  // namespace

bool build_from_grounding(const Shelf& initial, const SnapParams& p, Shelf& out,
                          const std::function<bool(long)>& stop,
                          const std::function<bool(const Shelf&)>& accept) {
    if (initial.planks.empty()) return false;
    double c_lo = -1e300, c_hi = 1e300;
    int axis = -1;
    for (size_t i = 0; i < initial.planks.size(); ++i) {
        const Plank& pl = initial.planks[i];
        if (!pl.horizontal() || (axis >= 0 && pl.length_axis() != axis)) return false;
        axis = pl.length_axis();
        Group g = group_of(initial, int(i));
        c_lo = std::max(c_lo, g.c_lo), c_hi = std::min(c_hi, g.c_hi);
    }
    if (c_lo > c_hi + 1e-9) return false;  // no band holds every item's plank
    // Bottom up first; each plank the builder could not hold then goes before the others that
    // failed fewer times ("squeaky wheel"): the columns an earlier chain took are its first.
    // Then all that again, each plank's +x end tried first too where its -x end's chain took
    // the way down of the other (issue 26), with as many tables again; each of those with bridges
    // tried before growing a plank under a vertical, then growing first (a grown plank can take
    // the room of another chain, a bridge too). A shelf built that `accept` rejects goes on to
    // the next options as well.
    const size_t n = initial.planks.size();
    std::vector<int> failures(n, 0), order(n);
    for (BuildOptions options : {BuildOptions{false, false}, BuildOptions{false, true},
                                 BuildOptions{true, false}, BuildOptions{true, true}}) {
        int tables = 0;
        for (int attempt = 0; attempt < kGroundingOrders; ++attempt) {
            for (size_t i = 0; i < n; ++i) order[i] = int(i);
            std::stable_sort(order.begin(), order.end(), [&](int u, int v) {
                if (failures[size_t(u)] != failures[size_t(v)])
                    return failures[size_t(u)] > failures[size_t(v)];
                return initial.planks[size_t(u)].center.z < initial.planks[size_t(v)].center.z;
            });
            TableBuilder b(initial, p, std::round((c_lo + c_hi) / 2), stop, tables, options);
            if (b.build(order, out)) {
                if (!accept || accept(out)) return true;
                break;  // built, but not taken: the next options
            }
            if (b.stopped() || b.failed() < 0) return false;
            if (order.front() == b.failed()) break;  // it fails alone: every order will
            ++failures[size_t(b.failed())];
        }
    }
    return false;
}

}  // namespace fab::shelf
