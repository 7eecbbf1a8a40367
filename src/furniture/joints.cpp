#include "furniture/joints.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fab::furniture {

JointKind parse_joint_kind(const std::string& s) {
    if (s == "auto") return JointKind::Auto;
    if (s == "finger") return JointKind::Finger;
    if (s == "dowel") return JointKind::Dowel;
    if (s == "none") return JointKind::None;
    throw InputError("", "--joints '" + s + "': expected auto, finger, dowel or none");
}

namespace {

struct Frame {
    Vec3 o, u, v, n;
    Vec2 to2d(Vec3 p) const { return {dot(p - o, u), dot(p - o, v)}; }
    Vec3 to3d(Vec2 p) const { return o + u * p.x + v * p.y; }
};

Frame frame_of(const PartGeometry& g) { return {g.origin, g.u, g.v, normalized(cross(g.u, g.v))}; }

// The 3D box around a part's slab (outline box swept along the normal by the thickness).
struct Box3 {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    void add(Vec3 p) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    bool near(const Box3& o, double tol) const {
        return lo.x <= o.hi.x + tol && o.lo.x <= hi.x + tol && lo.y <= o.hi.y + tol &&
               o.lo.y <= hi.y + tol && lo.z <= o.hi.z + tol && o.lo.z <= hi.z + tol;
    }
};

Box3 slab_box(const PartGeometry& g, const Frame& f, double t) {
    Box3 b;
    Bounds2 r = bounds(g.outline);
    for (double x : {r.min.x, r.max.x})
        for (double y : {r.min.y, r.max.y})
            for (double z : {0.0, t}) b.add(f.to3d({x, y}) + f.n * z);
    return b;
}

Path quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    Path p{a, b, c, d};
    if (signed_area(p) < 0) p = reversed(p);
    return p;
}

// The parameter intervals of segment a->b (t in [0, 1]) lying inside `shape`.
std::vector<std::pair<double, double>> inside_intervals(Vec2 a, Vec2 b, const Paths& shape) {
    std::vector<std::pair<double, double>> out;
    double len = distance(a, b);
    if (len <= 0) return out;
    for (const Path& piece : clip_polylines({{a, b}}, shape, true)) {
        if (piece.size() < 2) continue;
        double t0 = dot(piece.front() - a, b - a) / (len * len), t1 = dot(piece.back() - a, b - a) / (len * len);
        if (t0 > t1) std::swap(t0, t1);
        if ((t1 - t0) * len > 1e-3) out.push_back({t0, t1});
    }
    return out;
}

// The distance u along the edge p0 + e u moved so the point falls on a multiple of `grid` (the
// layout raster) when the edge is axis-parallel: finger boundaries then lie on pixel borders and
// complementary fingers of two parts fit into each other on the raster too.
double snapped(Vec2 p0, Vec2 e, double u, double grid) {
    if (grid <= 0) return u;
    for (int axis = 0; axis < 2; ++axis) {
        double ea = axis == 0 ? e.x : e.y, pa = axis == 0 ? p0.x : p0.y;
        if (std::abs(std::abs(ea) - 1) > 1e-9) continue;
        double c = pa + ea * u;
        return (std::round(c / grid) * grid - pa) * ea;
    }
    return u;
}

}  // namespace

JointedParts add_joints(const std::vector<PartGeometry>& parts, double t, const JointParams& params) {
    JointedParts out;
    const size_t n = parts.size();
    for (const PartGeometry& g : parts) out.outlines.push_back(g.outline), out.marks.push_back({});
    JointKind kind = params.kind == JointKind::Auto ? (t >= 20 ? JointKind::Dowel : JointKind::Finger) : params.kind;
    if (kind == JointKind::None) return out;
    std::vector<Frame> f;
    std::vector<Box3> box;
    for (const PartGeometry& g : parts)
        f.push_back(frame_of(g)), box.push_back(slab_box(g, f.back(), t));
    std::vector<Paths> add(n), cut(n);
    const double tol = 1e-3;
    for (size_t a = 0; a < n; ++a)
        for (size_t b = 0; b < n; ++b) {
            if (a == b || std::abs(dot(f[a].n, f[b].n)) > 0.05 || !box[a].near(box[b], tol))
                continue;
            // Edges of a lying on a face of b, with a on the outside of b's slab.
            const Path& ring = parts[a].outline.front();
            for (size_t k = 0, m = ring.size(); k < m; ++k) {
                Vec2 p0 = ring[k], p1 = ring[(k + 1) % m];
                double len = distance(p0, p1);
                if (len < 2 * t) continue;
                Vec3 q0 = f[a].to3d(p0), q1 = f[a].to3d(p1);
                double d0 = dot(q0 - f[b].o, f[b].n), d1 = dot(q1 - f[b].o, f[b].n);
                bool back = std::abs(d0) < tol && std::abs(d1) < tol;
                bool front = std::abs(d0 - t) < tol && std::abs(d1 - t) < tol;
                if (!back && !front) continue;
                Vec2 e = (p1 - p0) / len, inward = perp(e);  // outline CCW: interior on the left
                Vec3 in3 = f[a].u * inward.x + f[a].v * inward.y;
                if ((front && dot(in3, f[b].n) < 0.5) || (back && dot(in3, f[b].n) > -0.5)) continue;
                // Where the edge runs over b (both faces of a's slab must be on b).
                Vec2 b0 = f[b].to2d(q0), b1 = f[b].to2d(q1);
                Vec3 na = f[a].n * t;
                Vec2 c0 = f[b].to2d(q0 + na), c1 = f[b].to2d(q1 + na);
                auto i0 = inside_intervals(b0, b1, parts[b].outline), i1 = inside_intervals(c0, c1, parts[b].outline);
                for (auto [s0, s1] : i0) {
                    for (auto [r0, r1] : i1) {
                        double lo = std::max(s0, r0), hi = std::min(s1, r1);
                        double span = (hi - lo) * len;
                        if (span < 2 * t) continue;
                        Vec2 outward = -inward;
                        if (kind == JointKind::Finger) {
                            // An even number of cells, gap first and tab last: opposite edges of
                            // a plank (traversed in opposite directions) get complementary tabs,
                            // so two planks' tabbed ends can interleave in the layout.
                            double fw = params.finger_width > 0 ? params.finger_width : 3 * t;
                            int cells = 2 * std::max(1, int(std::round(span / (2 * fw))));
                            std::vector<double> cuts{lo * len};
                            for (int c = 1; c < cells; ++c)
                                cuts.push_back(std::clamp(
                                    snapped(p0, e, lo * len + c * span / cells, params.grid),
                                    cuts.back(), hi * len));
                            cuts.push_back(hi * len);
                            for (int c = 1; c < cells; c += 2) {
                                double u0 = cuts[c], u1 = cuts[c + 1];
                                if (u1 - u0 < 1e-6) continue;
                                Vec2 e0 = p0 + e * u0, e1 = p0 + e * u1;
                                add[a].push_back(quad(e0, e1, e1 + outward * t, e0 + outward * t));
                                Vec3 w0 = f[a].to3d(e0), w1 = f[a].to3d(e1);
                                cut[b].push_back(quad(f[b].to2d(w0), f[b].to2d(w1), f[b].to2d(w1 + na), f[b].to2d(w0 + na)));
                            }
                            ++out.finger_joints;
                        } else {
                            double dd = params.dowel_diameter > 0 ? params.dowel_diameter : t / 2.5;
                            int count = std::max(2, int(span / 150));
                            for (int c = 0; c < count; ++c) {
                                double u = lo * len + span * (c + 0.5) / count;
                                Vec3 w = f[a].to3d(p0 + e * u) + na * 0.5;
                                out.marks[b].push_back(circle(f[b].to2d(w), dd / 2, 24));
                            }
                            ++out.dowel_joints;
                        }
                    }
                }
            }
        }
    // Cross-halving: planks whose slabs cross each other's mid-plane inside both outlines.
    for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b < n; ++b) {
            Vec3 d = cross(f[a].n, f[b].n);
            if (norm(d) < 0.05 || !box[a].near(box[b], tol)) continue;
            d = normalized(d);
            // A point on both mid-planes.
            Vec3 ma = f[a].o + f[a].n * (t / 2), mb = f[b].o + f[b].n * (t / 2);
            Vec3 na = f[a].n, nb = f[b].n;
            double ha = dot(na, ma), hb = dot(nb, mb), c = dot(na, nb);
            double det = 1 - c * c;
            Vec3 p = na * ((ha - hb * c) / det) + nb * ((hb - ha * c) / det);
            double L = 1e5;
            Vec3 s0 = p - d * L, s1 = p + d * L;
            auto ia = inside_intervals(f[a].to2d(s0), f[a].to2d(s1), parts[a].outline);
            auto ib = inside_intervals(f[b].to2d(s0), f[b].to2d(s1), parts[b].outline);
            for (auto [a0, a1] : ia)
                for (auto [b0, b1] : ib) {
                    double lo = std::max(a0, b0), hi = std::min(a1, b1);
                    // Interleaved: the crossing is strictly inside both parts' line segments.
                    if ((hi - lo) * 2 * L < 2 * t) continue;
                    bool interleaved = std::abs(lo - a0) * 2 * L < tol || std::abs(hi - a1) * 2 * L < tol;
                    interleaved = interleaved && (std::abs(lo - b0) * 2 * L < tol || std::abs(hi - b1) * 2 * L < tol);
                    if (!interleaved) continue;
                    double mid = (lo + hi) / 2;
                    auto at = [&](double s) { return s0 + (s1 - s0) * s; };
                    // a is cut on [lo, mid] around b's slab, b on [mid, hi] around a's slab.
                    Vec3 wb = f[b].n * (t / 2), wa = f[a].n * (t / 2);
                    Vec3 x0 = at(lo - 1e-6), x1 = at(mid);
                    cut[a].push_back(quad(f[a].to2d(x0 - wb), f[a].to2d(x1 - wb), f[a].to2d(x1 + wb), f[a].to2d(x0 + wb)));
                    Vec3 y0 = at(mid), y1 = at(hi + 1e-6);
                    cut[b].push_back(quad(f[b].to2d(y0 - wa), f[b].to2d(y1 - wa), f[b].to2d(y1 + wa), f[b].to2d(y0 + wa)));
                    ++out.cross_halvings;
                }
        }
    for (size_t i = 0; i < n; ++i) {
        Paths shape = out.outlines[i];
        if (!add[i].empty()) shape = unite(shape, add[i]);
        if (!cut[i].empty()) shape = difference(shape, cut[i]);
        out.outlines[i] = clean(shape, 1e-4);
    }
    return out;
}

}  // namespace fab::furniture
