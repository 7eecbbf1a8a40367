#include "shelf/edit.h"

#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/progress.h"
#include "shelf/shelf_json.h"

namespace fab::shelf {

Move parse_move(const std::string& text) {
    size_t dot = text.find('.'), eq = text.find('=');
    auto bad = [&]() {
        return InputError("--move",
                          "expected PLANK.AXIS=DELTA (e.g. p3.z=40) with AXIS x, y, z or "
                          "length, got " +
                              quote(text));
    };
    if (dot == std::string::npos || eq == std::string::npos || eq < dot || dot == 0) throw bad();
    Move m;
    // Planks are labelled p0, p1, ... in the views and cut list; the bare number works too.
    const size_t skip = text[0] == 'p' || text[0] == 'P' ? 1 : 0;
    if (dot == skip) throw bad();
    std::string id = text.substr(skip, dot - skip), axis = text.substr(dot + 1, eq - dot - 1),
                val = text.substr(eq + 1);
    char* end = nullptr;
    long pid = std::strtol(id.c_str(), &end, 10);
    if (*end || pid < 0 || pid > 1000000) throw bad();
    m.plank = int(pid);
    if (axis == "x")
        m.axis = 0;
    else if (axis == "y")
        m.axis = 1;
    else if (axis == "z")
        m.axis = 2;
    else if (axis == "length" || axis == "l")
        m.axis = 3;
    else
        throw bad();
    m.delta = std::strtod(val.c_str(), &end);
    if (val.empty() || *end || !std::isfinite(m.delta) || std::abs(m.delta) > 1e5) throw bad();
    return m;
}

EditResult edit_shelf(const Shelf& s, const std::vector<Move>& moves, const DynamicParams& p,
                      bool prop_sag) {
    Stopwatch sw;
    std::vector<double> u = state_vector(s);
    std::vector<LinearConstraint> rows;
    for (const Move& m : moves) {
        if (m.plank < 0 || m.plank >= int(s.planks.size()))
            throw InputError("", "--move: no plank " + std::to_string(m.plank) +
                                     " (the shelf has " + std::to_string(s.planks.size()) + ")");
        int v = var_index(m.plank, m.axis);
        rows.push_back({{{v, 1.0}}, u[size_t(v)] + m.delta, "edit"});
    }
    DynamicResult d = dynamic_feasibility(s, rows, p);
    EditResult r;
    r.shelf = s;
    set_state(r.shelf, d.u);
    r.reached = d.reached;
    r.dynamic_constraints = d.dynamic_constraints;
    r.solves = d.solves;
    if (prop_sag) r.sag_pillars = prop_sagging_spans(r.shelf);
    r.sag = check_sag(r.shelf, r.shelf.material);
    r.feasible = assess(r.shelf, p.feasibility).feasible;
    r.seconds = sw.seconds();
    return r;
}

Json edit_shelf_json(const Json& shelf, const std::vector<Move>& moves, const std::string& file,
                     const DynamicParams& p, bool prop_sag) {
    Shelf s = shelf_from_json(shelf, file);
    EditResult r;
    try {
        r = edit_shelf(s, moves, p, prop_sag);
    } catch (const InputError& e) {
        throw InputError(file, e.what());
    }
    return {{"shelf", shelf_to_json(r.shelf)},
            {"reached", r.reached},
            {"feasible", r.feasible},
            {"dynamic_constraints", r.dynamic_constraints},
            {"sag", sag_json(r.sag)},
            {"sag_pillars", r.sag_pillars},
            {"seconds", r.seconds}};
}

}  // namespace fab::shelf
