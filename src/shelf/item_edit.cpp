#include "shelf/item_edit.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/progress.h"
#include "shelf/feasibility.h"

namespace fab::shelf {
namespace {

int find_item(const Shelf& s, const std::string& ref) {
    if (ref.size() > 1 && ref[0] == '#') {
        char* end = nullptr;
        long k = std::strtol(ref.c_str() + 1, &end, 10);
        if (!*end && k >= 0 && k < long(s.items.size())) return int(k);
        return -1;
    }
    for (size_t k = 0; k < s.items.size(); ++k)
        if (s.items[k].name == ref) return int(k);
    return -1;
}

// The shelf without item k: the plank under it may move while the item is out of the way.
Shelf without_item(const Shelf& s, int k) {
    Shelf t = s;
    t.items.erase(t.items.begin() + k);
    if (size_t(k) < t.item_plank.size()) t.item_plank.erase(t.item_plank.begin() + k);
    return t;
}

// Plank rows of a fraction t of the edit: a move carries the holding plank along; a resize
// past the plank's end (along its length) grows it by the excess, its other end staying put.
std::vector<LinearConstraint> plank_rows(const Shelf& s, int plank, const ItemEdit& e,
                                         const Box& box) {
    if (plank < 0 || plank >= int(s.planks.size())) return {};
    const Plank& p = s.planks[size_t(plank)];
    const int a = e.axis;
    if (!e.resize)
        return {{{{var_index(plank, a), 1.0}},
                 p.center[a] + (box.min[a] - s.items[size_t(e.item)].box.min[a]),
                 "item"}};
    if (a != p.length_axis() || a == 2) return {};
    double excess = box.max[a] - (p.center[a] + p.length / 2);
    if (excess <= 0) return {};
    return {{{{var_index(plank, 3), 1.0}}, p.length + excess, "item"},
            {{{var_index(plank, a), 1.0}}, p.center[a] + excess / 2, "item"}};
}

Box edited_box(const Box& b, const ItemEdit& e, double t) {
    Box r = b;
    if (!e.resize) r.min[e.axis] += t * e.delta;
    r.max[e.axis] += t * e.delta;
    return r;
}

// Fraction t of the edit: solve with the item out of the way, then put it back where its plank
// took it (a move) or at its new size (a resize). Feasible when the whole shelf assesses so.
bool try_fraction(const Shelf& s, const ItemEdit& e, double t, const DynamicParams& p,
                  EditResult& out) {
    const Item& it = s.items[size_t(e.item)];
    const int plank = size_t(e.item) < s.item_plank.size() ? s.item_plank[size_t(e.item)] : -1;
    Box target = edited_box(it.box, e, t);
    std::vector<LinearConstraint> rows = plank_rows(s, plank, e, target);
    Shelf rest = without_item(s, e.item);
    DynamicResult d;
    if (!rows.empty()) d = dynamic_feasibility(rest, rows, p);
    Shelf r = s;
    if (!rows.empty()) set_state(r, d.u);
    if (!e.resize && plank >= 0 && plank < int(s.planks.size())) {
        // The item stays where it sat on its plank, wherever the plank could go.
        double moved =
            r.planks[size_t(plank)].center[e.axis] - s.planks[size_t(plank)].center[e.axis];
        target = it.box;
        target.min[e.axis] += moved;
        target.max[e.axis] += moved;
    }
    r.items[size_t(e.item)].box = target;
    if (!assess(r, p.feasibility).feasible) return false;
    out.shelf = std::move(r);
    out.reached = t == 1 && (rows.empty() || d.reached) &&
                  std::abs(target.max[e.axis] - edited_box(it.box, e, 1).max[e.axis]) < 1e-6;
    out.dynamic_constraints += d.dynamic_constraints;
    out.solves += d.solves;
    return true;
}

}  // namespace

ItemEdit parse_item_edit(const std::string& text, const Shelf& s, bool resize,
                         const std::string& option) {
    size_t eq = text.find('='), dot = text.rfind('.', eq);
    auto bad = [&](const std::string& why) {
        return InputError(option, "expected ITEM.AXIS=DELTA (ITEM a name or #N, AXIS x, y or z), " +
                                      why + ", got " + quote(text));
    };
    if (eq == std::string::npos || dot == std::string::npos || dot == 0) throw bad("malformed");
    ItemEdit e;
    e.resize = resize;
    e.item = find_item(s, text.substr(0, dot));
    if (e.item < 0) throw bad("no such item");
    std::string axis = text.substr(dot + 1, eq - dot - 1), val = text.substr(eq + 1);
    if (axis.size() != 1 || axis[0] < 'x' || axis[0] > 'z') throw bad("unknown axis");
    e.axis = axis[0] - 'x';
    char* end = nullptr;
    e.delta = std::strtod(val.c_str(), &end);
    if (val.empty() || *end || !std::isfinite(e.delta) || std::abs(e.delta) > 1e5)
        throw bad("bad DELTA");
    if (resize && edited_box(s.items[size_t(e.item)].box, e, 1).size()[e.axis] < 1)
        throw bad("the item would shrink to nothing");
    return e;
}

EditResult edit_item(const Shelf& s, const ItemEdit& e, const DynamicParams& p) {
    Stopwatch sw;
    if (e.item < 0 || e.item >= int(s.items.size()))
        throw InputError("", "no item " + std::to_string(e.item));
    EditResult r;
    r.shelf = s;
    r.feasible = assess(s, p.feasibility).feasible;
    // Bisection on the part of the edit taken: [lo, hi] brackets the last feasible fraction.
    if (r.feasible && !try_fraction(s, e, 1, p, r)) {
        double lo = 0, hi = 1;
        while ((hi - lo) * std::abs(e.delta) > 0.5) {
            double m = (lo + hi) / 2;
            (try_fraction(s, e, m, p, r) ? lo : hi) = m;
        }
        r.reached = false;
    }
    r.feasible = assess(r.shelf, p.feasibility).feasible;
    r.seconds = sw.seconds();
    return r;
}

}  // namespace fab::shelf
