#include "topopt/problem_json.h"

#include <cmath>

#include "core/checked.h"
#include "core/error.h"
#include "core/memory_budget.h"

namespace fab::topopt {

namespace {

// Load cases are solved one by one every iteration: beyond a hundred the run takes hours and the
// displacement fields alone fill the memory (issue 19, row 22). A documented limit.
constexpr int kMaxLoadCases = 100;
// A force beyond a giganewton is no fablab part; squared in the compliance, 1e154 overflows and
// the OC bisection never ends (issue 19, row 2).
constexpr double kMaxForce = 1e9;

struct Reader {
    const std::string& file;

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw InputError(file, "field '" + where + "': " + what);
    }
    Vec2 point(const Json& j, const std::string& where) const {
        if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
            fail(where, "expected a point [x, y] in mm");
        Vec2 v{j[0].get<double>(), j[1].get<double>()};
        if (!std::isfinite(v.x) || !std::isfinite(v.y)) fail(where, "not finite");
        return v;
    }
    Path polygon(const Json& j, const std::string& where) const {
        if (!j.is_array() || j.size() < 3) fail(where, "expected a polygon of at least 3 points");
        Path path;
        for (size_t k = 0; k < j.size(); ++k)
            path.push_back(point(j[k], where + "[" + std::to_string(k) + "]"));
        if (long e = self_crossing_edge(path); e >= 0)
            fail(where, "self-intersecting polygon (edge " + std::to_string(e) + ")");
        return path;
    }
    // A region: "rect": [[x0, y0], [x1, y1]], "circle": {"center", "radius"} or "polygon".
    bool region(const Json& j, const std::string& where, Paths& out) const {
        if (j.contains("rect")) {
            const Json& r = j["rect"];
            if (!r.is_array() || r.size() != 2)
                fail(where + ".rect", "expected [[x0, y0], [x1, y1]]");
            Vec2 a = point(r[0], where + ".rect[0]"), b = point(r[1], where + ".rect[1]");
            out = {rectangle({std::min(a.x, b.x), std::min(a.y, b.y)},
                             {std::max(a.x, b.x), std::max(a.y, b.y)})};
            return true;
        }
        if (j.contains("circle")) {
            const Json& c = j["circle"];
            Vec2 center = point(member_or(c, "center", Json()), where + ".circle.center");
            double r = get_number(c, "radius", where + ".circle", file);
            if (!(r > 0)) fail(where + ".circle.radius", "must be positive");
            out = {circle(center, r, 64)};
            return true;
        }
        if (j.contains("polygon")) {
            out = {polygon(j["polygon"], where + ".polygon")};
            return true;
        }
        return false;
    }
    // The nodes a support or load acts on.
    std::vector<int> nodes(const Problem& p, const Json& j, const std::string& where) const {
        if (!j.is_object()) fail(where, "expected an object");
        auto check_inside = [&](Vec2 q, const std::string& w) {
            if (!inside_domain(p, q, 1e-6 * p.h))
                fail(w, "(" + std::to_string(q.x) + ", " + std::to_string(q.y) +
                            ") mm is outside the domain");
        };
        if (j.contains("point")) {
            Vec2 q = point(j["point"], where + ".point");
            check_inside(q, where + ".point");
            auto [i, k] = nearest_node(p, q);
            return {p.node(i, k)};
        }
        if (j.contains("segment")) {
            const Json& s = j["segment"];
            if (!s.is_array() || s.size() != 2)
                fail(where + ".segment", "expected [[x0, y0], [x1, y1]]");
            Vec2 a = point(s[0], where + ".segment[0]"), b = point(s[1], where + ".segment[1]");
            check_inside(a, where + ".segment[0]");
            check_inside(b, where + ".segment[1]");
            std::vector<int> n = nodes_near_segment(p, a, b, 0.5 * p.h);
            if (n.empty()) fail(where + ".segment", "touches no node of the grid");
            return n;
        }
        Paths shape;
        if (region(j, where, shape)) {
            Bounds2 b = bounds(shape);
            check_inside(b.center(), where);
            std::vector<int> n = nodes_in_region(p, shape);
            if (n.empty())
                fail(where,
                     "the region contains no node of the grid (make it larger than an element)");
            return n;
        }
        fail(where, "expected one of point, segment, rect, circle, polygon");
    }
};

std::vector<Vec2> node_points(const Problem& p, const std::vector<int>& nodes) {
    std::vector<Vec2> pts;
    for (int n : nodes) pts.push_back(p.node_position(n % (p.nelx + 1), n / (p.nelx + 1)));
    return pts;
}

}  // namespace

Filter parse_filter(const std::string& name, const std::string& file) {
    if (name == "sensitivity") return Filter::Sensitivity;
    if (name == "density") return Filter::Density;
    if (name == "none") return Filter::None;
    throw InputError(file, "filter must be sensitivity, density or none, got '" + name + "'");
}

std::string filter_name(Filter f) {
    return f == Filter::Sensitivity ? "sensitivity" : f == Filter::Density ? "density" : "none";
}

namespace {

using Anchors = std::vector<std::vector<Vec2>>;

// The grid: element size, domain and origin (the grid must be known before places can be turned
// into nodes).
void read_domain(const Json& j, const Reader& rd, Problem& p) {
    const std::string& file = rd.file;
    if (!j.contains("domain")) throw InputError(file, "missing field 'domain'");
    const Json& d = j["domain"];
    p.h = get_number_or(j, "element_size", 1.0, "", file);
    if (p.h <= 0) rd.fail("element_size", "must be positive");
    double w = get_number(d, "width", "domain", file),
           hgt = get_number(d, "height", "domain", file);
    if (w <= 0 || hgt <= 0) rd.fail("domain", "width and height must be positive");
    if (w / p.h > 1e5 || hgt / p.h > 1e5)
        rd.fail("domain", "too many elements for this element size");
    if (d.contains("origin")) p.origin = rd.point(d["origin"], "domain.origin");
    p.nelx = std::max(1, int(std::lround(w / p.h)));
    p.nely = std::max(1, int(std::lround(hgt / p.h)));
    if (long(p.nelx) * p.nely > 1'000'000)
        rd.fail("domain", "too many elements (at most 1 000 000): use a larger element_size");
}

// Material and the optimiser's parameters.
void read_parameters(const Json& j, const Reader& rd, Problem& p) {
    const std::string& file = rd.file;
    if (j.contains("material")) {
        const Json& m = j["material"];
        p.E0 = checked(get_number_or(m, "E", p.E0, "material", file), {1e-6, 1e12},
                       "field 'material.E'", file);
        p.Emin = p.E0 * get_number_or(m, "Emin_ratio", 1e-9, "material", file);
        p.nu = get_number_or(m, "nu", p.nu, "material", file);
        p.thickness = get_number_or(m, "thickness", p.thickness, "material", file);
    }
    p.volfrac = get_number_or(j, "volfrac", p.volfrac, "", file);
    if (j.contains("volfrac_schedule")) {
        if (!j["volfrac_schedule"].is_array())
            rd.fail("volfrac_schedule", "expected an array of numbers");
        for (const Json& v : j["volfrac_schedule"]) {
            if (!v.is_number()) rd.fail("volfrac_schedule", "expected an array of numbers");
            p.volfrac_schedule.push_back(v.get<double>());
        }
    }
    p.penal = get_number_or(j, "penal", p.penal, "", file);
    p.rmin = get_number_or(j, "rmin", p.rmin, "", file);
    p.tol = get_number_or(j, "tol", p.tol, "", file);
    double it = get_number_or(j, "max_iter", 200, "", file);
    if (it < 1 || it > 100000) rd.fail("max_iter", "must be in [1, 100000]");
    p.max_iter = int(it);
    if (j.contains("filter")) {
        if (!j["filter"].is_string()) rd.fail("filter", "expected a string");
        p.filter = parse_filter(j["filter"].get<std::string>(), file);
    }
}

void read_supports(const Json& j, const Reader& rd, Problem& p, Anchors* anchors) {
    if (!j.contains("supports")) return;
    if (!j["supports"].is_array()) rd.fail("supports", "expected an array");
    for (size_t k = 0; k < j["supports"].size(); ++k) {
        const Json& s = j["supports"][k];
        std::string where = "supports[" + std::to_string(k) + "]";
        std::string fix = get_string_or(s, "fix", "xy", where, rd.file);
        if (fix != "x" && fix != "y" && fix != "xy")
            rd.fail(where + ".fix", "expected \"x\", \"y\" or \"xy\"");
        std::vector<int> n = rd.nodes(p, s, where);
        fix_nodes(p, n, fix != "y", fix != "x");
        if (anchors) anchors->push_back(node_points(p, n));
    }
}

void read_loads(const Json& j, const Reader& rd, Problem& p, Anchors* anchors) {
    if (!j.contains("loads")) return;
    const std::string& file = rd.file;
    if (!j["loads"].is_array()) rd.fail("loads", "expected an array");
    for (size_t k = 0; k < j["loads"].size(); ++k) {
        const Json& l = j["loads"][k];
        std::string where = "loads[" + std::to_string(k) + "]";
        std::vector<int> n = rd.nodes(p, l, where);
        Vec2 f = rd.point(member_or(l, "force", Json()), where + ".force");
        checked(f.x, {-kMaxForce, kMaxForce}, "field '" + where + ".force[0]' (N)", file);
        checked(f.y, {-kMaxForce, kMaxForce}, "field '" + where + ".force[1]' (N)", file);
        double c = get_number_or(l, "case", 0, where, file);
        if (c < 0 || c >= kMaxLoadCases || c != std::floor(c))
            rd.fail(where + ".case", "expected an integer in [0, " +
                                         std::to_string(kMaxLoadCases - 1) + "] (at most " +
                                         std::to_string(kMaxLoadCases) + " load cases)");
        check_memory((c + 1) * double(p.dofs()) * 8 * 4, "load case " + std::to_string(int(c)),
                     file);
        add_force(p, int(c), n, f);
        if (anchors) anchors->push_back(node_points(p, n));
    }
}

void read_passive(const Json& j, const Reader& rd, Problem& p) {
    if (!j.contains("passive")) return;
    if (!j["passive"].is_array()) rd.fail("passive", "expected an array");
    for (size_t k = 0; k < j["passive"].size(); ++k) {
        const Json& r = j["passive"][k];
        std::string where = "passive[" + std::to_string(k) + "]";
        if (!r.is_object()) rd.fail(where, "expected an object");
        std::string type = get_string_or(r, "type", "void", where, rd.file);
        if (type != "void" && type != "solid")
            rd.fail(where + ".type", "expected \"void\" or \"solid\"");
        Paths shape;
        if (!rd.region(r, where, shape)) rd.fail(where, "expected one of rect, circle, polygon");
        set_passive(p, shape, type == "void" ? Passive::Void : Passive::Solid);
    }
}

Problem parse_problem(const Json& j, const std::string& file, Anchors* anchors) {
    Reader rd{file};
    if (!j.is_object()) throw InputError(file, "expected a JSON object");
    Problem p;
    read_domain(j, rd, p);
    read_parameters(j, rd, p);
    read_supports(j, rd, p, anchors);
    read_loads(j, rd, p, anchors);
    read_passive(j, rd, p);
    try {
        validate(p);
    } catch (const InputError& e) {
        throw InputError(file, e.what());
    }
    return p;
}

}  // namespace

Problem problem_from_json(const Json& j, const std::string& file,
                          std::vector<std::vector<Vec2>>* anchors) {
    try {
        return parse_problem(j, file, anchors);
    } catch (const Json::exception& e) {  // a field of the wrong JSON type
        throw InputError(file, std::string("unexpected JSON value: ") + e.what());
    }
}

Problem read_problem(const std::string& path, std::vector<std::vector<Vec2>>* anchors) {
    return problem_from_json(read_json_file(path), path, anchors);
}

}  // namespace fab::topopt
