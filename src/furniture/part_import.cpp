#include "furniture/part_import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "furniture/flatten.h"

namespace fab::furniture {

int arc_segments(double radius, double sweep, double tolerance) {
    const double r = std::abs(radius), t = std::min(tolerance, 0.5 * r);
    // A chord of angle a deviates r (1 - cos(a / 2)) from the arc.
    const double step = r > 0 && t > 0 ? 2 * std::acos(1 - t / r) : kPi / 8;
    return std::clamp(int(std::ceil(std::abs(sweep) / std::max(step, 1e-6))), 1, 100000);
}

void append_arc(Path& out, Vec2 c, double radius, double a0, double sweep, double tolerance,
                bool with_end) {
    append_ellipse(out, c, radius, radius, 0, a0, sweep, tolerance, with_end);
}

void append_ellipse(Path& out, Vec2 c, double rx, double ry, double phi, double t0, double sweep,
                    double tolerance, bool with_end) {
    const int n = arc_segments(std::max(std::abs(rx), std::abs(ry)), sweep, tolerance);
    const double cp = std::cos(phi), sp = std::sin(phi);
    for (int k = 0; k <= n; ++k) {
        if (k == n && !with_end) break;
        const double t = t0 + sweep * k / n;
        const double x = rx * std::cos(t), y = ry * std::sin(t);
        out.push_back({c.x + cp * x - sp * y, c.y + sp * x + cp * y});
    }
}

namespace {

double flatness(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3) {
    // Largest distance of the control points from the chord (bounds the curve's distance).
    const Vec2 d = p3 - p0;
    const double len = std::hypot(d.x, d.y);
    auto dist = [&](Vec2 q) {
        const Vec2 e = q - p0;
        return len > 0 ? std::abs(d.x * e.y - d.y * e.x) / len : std::hypot(e.x, e.y);
    };
    return std::max(dist(p1), dist(p2));
}

void cubic_rec(Path& out, Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double tol, int depth) {
    if (depth >= 16 || flatness(p0, p1, p2, p3) <= tol) {
        out.push_back(p3);
        return;
    }
    const Vec2 a = (p0 + p1) * 0.5, b = (p1 + p2) * 0.5, c = (p2 + p3) * 0.5;
    const Vec2 ab = (a + b) * 0.5, bc = (b + c) * 0.5, m = (ab + bc) * 0.5;
    cubic_rec(out, p0, a, ab, m, tol, depth + 1);
    cubic_rec(out, m, bc, c, p3, tol, depth + 1);
}

}  // namespace

void append_cubic(Path& out, Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double tolerance) {
    cubic_rec(out, p0, p1, p2, p3, tolerance, 0);
}

void append_bulge(Path& out, Vec2 a, Vec2 b, double bulge, double tolerance) {
    const Vec2 d = b - a;
    const double chord = std::hypot(d.x, d.y);
    if (std::abs(bulge) < 1e-12 || chord <= 0) {
        out.push_back(b);
        return;
    }
    const double theta = 4 * std::atan(bulge);  // signed sweep
    const double radius = chord / (2 * std::sin(std::abs(theta) / 2));
    // The centre lies on the chord's bisector, to the left for a counter-clockwise arc.
    const double h = radius * std::cos(std::abs(theta) / 2);
    const Vec2 mid = (a + b) * 0.5, left{-d.y / chord, d.x / chord};
    // h is negative past a half turn: the centre is then on the other side.
    const Vec2 c = mid + left * ((bulge > 0 ? 1 : -1) * h);
    const double a0 = std::atan2(a.y - c.y, a.x - c.x);
    const size_t first = out.size();
    append_arc(out, c, radius, a0, theta, tolerance, true);
    out.erase(out.begin() + long(first));  // a itself is already there
    out.back() = b;
}

namespace {

std::string at(Vec2 p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g) mm", p.x, p.y);
    return buf;
}

double dist(Vec2 a, Vec2 b) {
    return std::hypot(a.x - b.x, a.y - b.y);
}

// Joins the open pieces end to end into closed rings (reversing pieces where needed).
std::vector<DrawingPiece> chain_pieces(std::vector<DrawingPiece> open, const std::string& file,
                                       double join) {
    std::vector<DrawingPiece> closed;
    std::vector<char> used(open.size(), 0);
    for (size_t s = 0; s < open.size(); ++s) {
        if (used[s]) continue;
        used[s] = 1;
        DrawingPiece chain = open[s];
        while (dist(chain.points.front(), chain.points.back()) > join) {
            const Vec2 end = chain.points.back();
            size_t next = open.size();
            bool flip = false;
            for (size_t k = 0; k < open.size() && next == open.size(); ++k) {
                if (used[k]) continue;
                if (dist(open[k].points.front(), end) <= join)
                    next = k;
                else if (dist(open[k].points.back(), end) <= join)
                    next = k, flip = true;
            }
            if (next == open.size())
                throw InputError(
                    file, "open contour" +
                              (chain.layer.empty() ? "" : " on layer '" + chain.layer + "'") +
                              ": from " + at(chain.points.front()) + " to " + at(end) +
                              ", nothing joins there");
            used[next] = 1;
            Path p = open[next].points;
            if (flip) std::reverse(p.begin(), p.end());
            chain.points.insert(chain.points.end(), p.begin() + 1, p.end());
        }
        chain.points.pop_back();
        chain.closed = true;
        closed.push_back(std::move(chain));
    }
    return closed;
}

// Drops repeated points (closer than `join`), the closing point included.
Path dedupe(const Path& p, double join) {
    Path r;
    for (Vec2 v : p)
        if (r.empty() || dist(r.back(), v) > join) r.push_back(v);
    while (r.size() > 1 && dist(r.front(), r.back()) <= join) r.pop_back();
    return r;
}

struct Contour {
    Path ring;
    std::string layer;
    double area = 0;  // absolute
    int parent = -1, depth = 0;
};

// A vertex of `inner` strictly inside or outside `outer` (touching vertices say nothing).
int containment(const Path& inner, const Path& outer) {
    for (Vec2 v : inner)
        if (int r = point_in_polygon(v, outer); r != -1) return r;
    return 0;
}

}  // namespace

std::vector<ImportedPart> parts_from_pieces(std::vector<DrawingPiece> pieces,
                                            const std::string& file, const ImportParams& p) {
    std::string stem = file.substr(file.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    std::vector<DrawingPiece> open, rings;
    for (DrawingPiece& piece : pieces) {
        if (piece.points.size() < 2) continue;
        if (!piece.closed && dist(piece.points.front(), piece.points.back()) <= p.join)
            piece.closed = true;
        (piece.closed ? rings : open).push_back(std::move(piece));
    }
    for (DrawingPiece& c : chain_pieces(std::move(open), file, p.join))
        rings.push_back(std::move(c));
    std::vector<Contour> contours;
    for (DrawingPiece& r : rings) {
        Contour c{dedupe(r.points, p.join), r.layer};
        for (Vec2 v : c.ring)
            if (!(std::abs(v.x) <= kMaxCoordinateMm && std::abs(v.y) <= kMaxCoordinateMm))
                throw InputError(file, "coordinate out of range at " + at(v));
        c.area = std::abs(signed_area(c.ring));
        if (c.ring.size() < 3 || c.area <= p.join * p.join) continue;  // a dot or a slit
        if (long e = self_crossing_edge(c.ring); e >= 0)
            throw InputError(file, "self-intersecting contour near " + at(c.ring[size_t(e)]));
        if (!is_ccw(c.ring)) c.ring = reversed(c.ring);
        contours.push_back(std::move(c));
    }
    if (contours.empty()) throw InputError(file, "no closed contour in the drawing");
    std::stable_sort(contours.begin(), contours.end(),
                     [](const Contour& a, const Contour& b) { return a.area > b.area; });
    for (size_t i = 0; i < contours.size(); ++i) {
        const Bounds2 bi = bounds(contours[i].ring);
        for (size_t j = i; j-- > 0;) {  // the smallest larger contour holding it
            const Bounds2 bj = bounds(contours[j].ring);
            if (bi.min.x < bj.min.x || bi.min.y < bj.min.y || bi.max.x > bj.max.x ||
                bi.max.y > bj.max.y)
                continue;
            if (containment(contours[i].ring, contours[j].ring) == 1) {
                contours[i].parent = int(j);
                contours[i].depth = contours[j].depth + 1;
                break;
            }
        }
    }
    std::vector<ImportedPart> parts;
    std::vector<int> part_of(contours.size(), -1);
    for (size_t i = 0; i < contours.size(); ++i) {
        const Contour& c = contours[i];
        if (c.depth % 2 == 0) {
            part_of[i] = int(parts.size());
            parts.push_back({stem + "-" + std::to_string(parts.size() + 1), c.layer, {c.ring}});
        } else {
            part_of[i] = part_of[size_t(c.parent)];
            parts[size_t(part_of[i])].shape.push_back(reversed(c.ring));
        }
    }
    return parts;
}

std::vector<ImportedPart> read_parts(const std::string& file, const ImportParams& p) {
    std::string ext = file.size() >= 4 ? file.substr(file.size() - 4) : "";
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".dxf") return read_dxf_parts(file, p);
    if (ext == ".svg") return read_svg_parts(file, p);
    throw InputError(file, "expected a .dxf or .svg drawing (or a .json instance or job)");
}

}  // namespace fab::furniture
