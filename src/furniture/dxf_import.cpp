// The DXF side of part_import.h: ASCII DXF of any release, the ENTITIES section only.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/xml_lite.h"
#include "furniture/flatten.h"
#include "furniture/part_import.h"

namespace fab::furniture {

namespace {

struct Group {
    int code = 0;
    std::string value;
};

std::string trimmed(std::string v) {
    while (!v.empty() && (v.back() == '\r' || v.back() == ' ' || v.back() == '\t')) v.pop_back();
    size_t k = 0;
    while (k < v.size() && (v[k] == ' ' || v[k] == '\t')) ++k;
    return v.substr(k);
}

std::vector<Group> read_groups(const std::string& text, const std::string& file) {
    if (text.rfind("AutoCAD Binary DXF", 0) == 0)
        throw InputError(file, "binary DXF is not read: save it as ASCII DXF");
    std::vector<Group> g;
    std::istringstream in(text);
    std::string code, value;
    long line = 0;
    while (std::getline(in, code)) {
        ++line;
        code = trimmed(code);
        if (code.empty() && in.peek() == EOF) break;
        long long c = 0;
        if (!parse_int(code, c) || c < -10000 || c > 10000)
            throw InputError(file, "line " + std::to_string(line) +
                                       ": expected a DXF group code, found " + quote(code));
        if (!std::getline(in, value))
            throw InputError(file, "line " + std::to_string(line) + ": group code without a value");
        ++line;
        g.push_back({int(c), trimmed(value)});
    }
    if (g.empty()) throw InputError(file, "empty file (expected a DXF drawing)");
    return g;
}

// Millimetres per drawing unit for $INSUNITS (0: unitless, taken as millimetres).
double unit_scale(long long units, const std::string& file) {
    switch (units) {
        case 0:
        case 4:
            return 1;
        case 1:
            return 25.4;
        case 2:
            return 304.8;
        case 5:
            return 10;
        case 6:
            return 1000;
        case 8:
            return 25.4e-6;
        case 9:
            return 0.0254;
        case 10:
            return 914.4;
        case 13:
            return 1e-3;
        case 14:
            return 100;
        default:
            throw InputError(file, "$INSUNITS " + std::to_string(units) +
                                       " is not a length unit for cutting (use mm or inches)");
    }
}

// One entity: its groups up to the next code 0.
struct Entity {
    std::string type;
    std::vector<Group> groups;
    std::string layer() const {
        for (const Group& g : groups)
            if (g.code == 8) return g.value;
        return "";
    }
};

class EntityReader {
  public:
    EntityReader(const Entity& e, const std::string& file) : e_(e), file_(file) {}
    double num(int code, double fallback) const {
        for (const Group& g : e_.groups)
            if (g.code == code) return parse(g);
        return fallback;
    }
    std::vector<double> all(int code) const {
        std::vector<double> v;
        for (const Group& g : e_.groups)
            if (g.code == code) v.push_back(parse(g));
        return v;
    }
    // Mirrored object coordinates (extrusion 0 0 -1, as some CAM tools write): x flips.
    double ocs_x() const { return num(230, 1) < 0 ? -1 : 1; }

  private:
    double parse(const Group& g) const {
        double d = 0;
        if (!parse_double(g.value, d) || !(std::abs(d) < 1e12))
            throw InputError(file_, e_.type + ": group " + std::to_string(g.code) +
                                        " is not a number: " + quote(g.value));
        return d;
    }
    const Entity& e_;
    const std::string& file_;
};

// Vertices with their bulges (LWPOLYLINE: 10/20/42 in sequence) as points.
Path bulged_path(const std::vector<Vec2>& v, const std::vector<double>& bulge, bool closed,
                 double tol) {
    Path out;
    if (v.empty()) return out;
    out.push_back(v[0]);
    const size_t n = v.size(), edges = closed ? n : n - 1;
    for (size_t k = 0; k < edges; ++k)
        append_bulge(out, v[k], v[(k + 1) % n], k < bulge.size() ? bulge[k] : 0, tol);
    if (closed) out.pop_back();
    return out;
}

DrawingPiece lwpolyline(const Entity& e, const EntityReader& r, double tol) {
    std::vector<Vec2> v;
    std::vector<double> bulge;
    for (size_t k = 0; k < e.groups.size(); ++k) {
        const Group& g = e.groups[k];
        double d = 0;
        parse_double(g.value, d);
        if (g.code == 10) v.push_back({d * r.ocs_x(), 0}), bulge.push_back(0);
        if (g.code == 20 && !v.empty()) v.back().y = d;
        if (g.code == 42 && !bulge.empty()) bulge.back() = d * r.ocs_x();
    }
    const bool closed = (long(r.num(70, 0)) & 1) != 0;
    return {bulged_path(v, bulge, closed, tol), closed, e.layer()};
}

// The point of a NURBS curve at u (de Boor on homogeneous points).
Vec2 nurbs_point(const std::vector<Vec2>& cp, const std::vector<double>& w,
                 const std::vector<double>& knots, int p, double u) {
    const int n = int(cp.size());
    int k = p;
    while (k + 1 < n && u >= knots[size_t(k + 1)]) ++k;
    std::vector<double> x(size_t(p + 1)), y(size_t(p + 1)), h(size_t(p + 1));
    for (int j = 0; j <= p; ++j) {
        const size_t i = size_t(std::clamp(j + k - p, 0, n - 1));
        const double wi = i < w.size() ? w[i] : 1;
        x[size_t(j)] = cp[i].x * wi, y[size_t(j)] = cp[i].y * wi, h[size_t(j)] = wi;
    }
    for (int r = 1; r <= p; ++r)
        for (int j = p; j >= r; --j) {
            const double lo = knots[size_t(j + k - p)], hi = knots[size_t(j + 1 + k - r)];
            const double a = hi > lo ? (u - lo) / (hi - lo) : 0;
            x[size_t(j)] = (1 - a) * x[size_t(j - 1)] + a * x[size_t(j)];
            y[size_t(j)] = (1 - a) * y[size_t(j - 1)] + a * y[size_t(j)];
            h[size_t(j)] = (1 - a) * h[size_t(j - 1)] + a * h[size_t(j)];
        }
    const double hw = h[size_t(p)] != 0 ? h[size_t(p)] : 1;
    return {x[size_t(p)] / hw, y[size_t(p)] / hw};
}

DrawingPiece spline(const Entity& e, const EntityReader& r, const std::string& file) {
    std::vector<double> xs = r.all(10), ys = r.all(20), knots = r.all(40), w = r.all(41);
    const int p = int(r.num(71, 3));
    const bool closed = (long(r.num(70, 0)) & 1) != 0;
    std::vector<Vec2> cp;
    for (size_t k = 0; k < std::min(xs.size(), ys.size()); ++k)
        cp.push_back({xs[k] * r.ocs_x(), ys[k]});
    DrawingPiece piece{{}, closed, e.layer()};
    if (cp.empty()) {  // fit points only: the polyline through them
        xs = r.all(11), ys = r.all(21);
        for (size_t k = 0; k < std::min(xs.size(), ys.size()); ++k)
            piece.points.push_back({xs[k], ys[k]});
        return piece;
    }
    if (p < 1 || p > 10 || knots.size() != cp.size() + size_t(p) + 1)
        throw InputError(file, "SPLINE on layer '" + e.layer() +
                                   "': " + std::to_string(knots.size()) + " knots for " +
                                   std::to_string(cp.size()) + " control points of degree " +
                                   std::to_string(p));
    const double u0 = knots[size_t(p)], u1 = knots[cp.size()];
    const int n = std::clamp(int(cp.size()) * 12, 16, 4000);
    for (int k = 0; k <= n; ++k)
        piece.points.push_back(nurbs_point(cp, w, knots, p, u0 + (u1 - u0) * k / n));
    return piece;
}

std::vector<DrawingPiece> entity_pieces(const std::vector<Entity>& entities, size_t& k,
                                        const std::string& file, double tol) {
    const Entity& e = entities[k];
    const EntityReader r(e, file);
    const double fx = r.ocs_x();
    const Vec2 c{r.num(10, 0) * fx, r.num(20, 0)};
    if (e.type == "LINE") return {{{c, {r.num(11, 0) * fx, r.num(21, 0)}}, false, e.layer()}};
    if (e.type == "CIRCLE") {
        DrawingPiece d{{}, true, e.layer()};
        append_arc(d.points, c, r.num(40, 0), 0, 2 * kPi, tol, false);
        return {d};
    }
    if (e.type == "ARC") {
        double a0 = deg2rad(r.num(50, 0)), a1 = deg2rad(r.num(51, 360));
        double sweep = std::fmod(a1 - a0, 2 * kPi);
        if (sweep <= 0) sweep += 2 * kPi;
        if (fx < 0) a0 = kPi - a0, sweep = -sweep;  // mirrored: the arc runs clockwise
        DrawingPiece d{{}, false, e.layer()};
        append_arc(d.points, c, r.num(40, 0), a0, sweep, tol);
        return {d};
    }
    if (e.type == "ELLIPSE") {
        const Vec2 major{r.num(11, 0) * fx, r.num(21, 0)};
        const double rx = std::hypot(major.x, major.y), ry = rx * r.num(40, 1);
        const double t0 = r.num(41, 0), t1 = r.num(42, 2 * kPi);
        double sweep = t1 - t0;
        if (sweep <= 0) sweep += 2 * kPi;
        const bool full = std::abs(sweep - 2 * kPi) < 1e-9;
        DrawingPiece d{{}, full, e.layer()};
        append_ellipse(d.points, c, rx, ry * fx, std::atan2(major.y, major.x), t0, sweep, tol,
                       !full);
        return {d};
    }
    if (e.type == "LWPOLYLINE") return {lwpolyline(e, r, tol)};
    if (e.type == "SPLINE") return {spline(e, r, file)};
    if (e.type == "POLYLINE") {
        std::vector<Vec2> v;
        std::vector<double> bulge;
        const bool closed = (long(r.num(70, 0)) & 1) != 0;
        while (k + 1 < entities.size() && entities[k + 1].type == "VERTEX") {
            const EntityReader vr(entities[++k], file);
            v.push_back({vr.num(10, 0) * fx, vr.num(20, 0)});
            bulge.push_back(vr.num(42, 0) * fx);
        }
        return {{bulged_path(v, bulge, closed, tol), closed, e.layer()}};
    }
    if (e.type == "INSERT")
        throw InputError(file, "block references (INSERT) are not read: explode the blocks first");
    return {};  // TEXT, DIMENSION, POINT, SEQEND, ...: not cut geometry
}

}  // namespace

std::vector<ImportedPart> parse_dxf_parts(const std::string& text, const std::string& file,
                                          const ImportParams& p) {
    const std::vector<Group> g = read_groups(text, file);
    double scale = 1;
    std::vector<Entity> entities;
    std::string section;
    bool in_entities = false, saw_entities = false;
    for (size_t k = 0; k < g.size(); ++k) {
        if (g[k].code == 0 && g[k].value == "SECTION" && k + 1 < g.size() && g[k + 1].code == 2) {
            section = g[k + 1].value;
            in_entities = section == "ENTITIES";
            saw_entities = saw_entities || in_entities;
        } else if (g[k].code == 0 && g[k].value == "ENDSEC")
            section.clear(), in_entities = false;
        else if (section == "HEADER" && g[k].code == 9 && g[k].value == "$INSUNITS" &&
                 k + 1 < g.size()) {
            long long u = 0;
            if (!parse_int(g[k + 1].value, u)) throw InputError(file, "$INSUNITS is not a number");
            scale = unit_scale(u, file);
        } else if (in_entities && g[k].code == 0) {
            entities.push_back({g[k].value, {}});
        } else if (in_entities && !entities.empty()) {
            entities.back().groups.push_back(g[k]);
        }
    }
    if (!saw_entities) throw InputError(file, "not a DXF drawing (no ENTITIES section)");
    std::vector<DrawingPiece> pieces;
    for (size_t k = 0; k < entities.size(); ++k)
        for (DrawingPiece& d : entity_pieces(entities, k, file, p.tolerance / scale)) {
            for (Vec2& v : d.points) v = v * scale;
            pieces.push_back(std::move(d));
        }
    return parts_from_pieces(std::move(pieces), file, p);
}

std::vector<ImportedPart> read_dxf_parts(const std::string& file, const ImportParams& p) {
    return parse_dxf_parts(read_file(file), file, p);
}

}  // namespace fab::furniture
