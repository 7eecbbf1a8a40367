#include "mechanism/part_geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "mechanism/layered_mesh.h"
#include "mechanism/sweep.h"

namespace fab::mechanism {

double z_bottom(int l, const GeometryParams& g) {
    return (g.t + g.s) * l;
}
double z_top(int h, const GeometryParams& g) {
    return (g.t + g.s) * (h + 1) - g.s;
}

namespace {

enum class FeatureType { Bulge, Hole, Pin, Fin };

struct Feature {
    FeatureType type;
    Paths shape;        // owner's frame
    double z0, z1;      // where it is material (or removed, for holes)
    double cz0, cz1;    // where it carves others (fins: wider than z0..z1)
    int partner = -1;   // pins: the node whose sweep does not cut it
    bool axle = false;  // a pin of an including part through the whole of its partner
};

struct Range {
    double z0, z1;
    bool contains(double z) const { return z > z0 && z < z1; }
};

// Material islands below the area a nozzle can lay (carving leaves such slivers between two
// sweeps) are dropped, as are holes that small inside them: their walls would pass within
// rounding of others and leave the mesh non-manifold. Less material cannot collide; a filled
// hole this small is within the contact clearance.
Paths drop_slivers(const Paths& section, double min_area = 0.5) {
    Paths out;
    for (const PolygonWithHoles& piece : to_polygons(section)) {
        if (std::abs(signed_area(piece.outer)) < min_area) continue;
        out.push_back(piece.outer);
        for (const Path& hole : piece.holes)
            if (std::abs(signed_area(hole)) >= 0.05) out.push_back(hole);
    }
    return out;
}

// A box along the principal axis of a section's vertices: tight around a bar at any angle,
// unlike its axis-aligned bounds, so that parts that never come near each other are told apart
// with a few dot products per pose (separating axes) instead of a swept union.
struct Box {
    Vec2 c, u{1, 0};          // centre, unit axis (the other is perp(u))
    double hu = -1, hv = -1;  // half extents; negative: empty
    static Box of(const Paths& p) {
        Box b;
        double n = 0, sx = 0, sy = 0;
        for (const Path& ring : p)
            for (Vec2 v : ring) n += 1, sx += v.x, sy += v.y;
        if (n == 0) return b;
        const Vec2 m{sx / n, sy / n};
        double xx = 0, yy = 0, xy = 0;
        for (const Path& ring : p)
            for (Vec2 v : ring)
                xx += (v.x - m.x) * (v.x - m.x), yy += (v.y - m.y) * (v.y - m.y),
                    xy += (v.x - m.x) * (v.y - m.y);
        const double a = 0.5 * std::atan2(2 * xy, xx - yy);
        b.u = {std::cos(a), std::sin(a)};
        const Vec2 w = perp(b.u);
        double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
        for (const Path& ring : p)
            for (Vec2 v : ring) {
                u0 = std::min(u0, dot(v, b.u)), u1 = std::max(u1, dot(v, b.u));
                v0 = std::min(v0, dot(v, w)), v1 = std::max(v1, dot(v, w));
            }
        b.c = b.u * (0.5 * (u0 + u1)) + w * (0.5 * (v0 + v1));
        b.hu = 0.5 * (u1 - u0), b.hv = 0.5 * (v1 - v0);
        return b;
    }
    Box placed(const Pose& p) const {
        Box b = *this;
        b.c = apply(p, c);
        b.u = rotate(u, p.angle);
        return b;
    }
    bool empty() const { return hu < 0; }
    double radius_along(Vec2 axis) const {
        return hu * std::abs(dot(u, axis)) + hv * std::abs(dot(perp(u), axis));
    }
    // Closer than `margin` (or overlapping)?
    bool near(const Box& o, double margin) const {
        if (empty() || o.empty()) return false;
        for (Vec2 axis : {u, perp(u), o.u, perp(o.u)})
            if (std::abs(dot(o.c - c, axis)) > radius_along(axis) + o.radius_along(axis) + margin)
                return false;
        return true;
    }
};

class Builder {
  public:
    Builder(const Scene& scene, const Simulation& sim, const Analysis& an, const LayoutGraph& graph,
            const DepthLayout& depth, const ChassisShape& chassis, const GeometryParams& g)
        : scene_(scene),
          sim_(sim),
          an_(an),
          graph_(graph),
          depth_(depth),
          chassis_(chassis),
          g_(g),
          n_(an.nodes()),
          features_(n_),
          own_(n_) {}

    std::vector<PartSolid> run() {
        ancestors();
        own_ranges();
        joint_features();
        trim_axles();
        fin_features();
        breakpoints();
        std::vector<PartSolid> out;
        for (int i = 0; i < n_; ++i) out.push_back(solid(i));
        return out;
    }

  private:
    const Scene& scene_;
    const Simulation& sim_;
    const Analysis& an_;
    const LayoutGraph& graph_;
    const DepthLayout& depth_;
    const ChassisShape& chassis_;
    const GeometryParams& g_;
    int n_;
    std::vector<std::vector<Feature>> features_;
    std::vector<std::vector<Range>> own_;
    std::vector<std::vector<char>> ancestor_;  // ancestor_[i][j]: j includes i (transitively)
    std::vector<double> zs_;
    std::vector<std::vector<Paths>> variants_;  // per node: distinct uncarved carving sections
    std::vector<std::vector<Paths>> dilated_;   // the same, dilated by the clearance
    std::map<std::pair<int, int>, std::vector<Pose>> poses_;
    std::map<std::tuple<int, int, int>, Paths> swept_;
    std::map<std::vector<long>, Paths> carved_;  // per part: own-section variant + cuts → result
    std::vector<Paths> own_variants_;
    std::vector<Box> extent_;
    std::vector<Bounds2> extent_bounds_;  // the same, axis-aligned

    int variant_of_own(int, const Paths& section) {
        for (size_t k = 0; k < own_variants_.size(); ++k)
            if (own_variants_[k] == section) return static_cast<int>(k);
        own_variants_.push_back(section);
        return static_cast<int>(own_variants_.size()) - 1;
    }

    int part(int node) const { return an_.part_of_node[node]; }
    Pose pose0(int node) const {
        return part(node) < 0 ? Pose{} : sim_.frames[0].poses[part(node)];
    }
    Paths to_local(int node, const Paths& world) const {
        Paths out = world;
        Pose p = pose0(node);
        for (Path& ring : out)
            for (Vec2& v : ring) v = apply_inverse(p, v);
        return out;
    }
    Paths disk(int node, Vec2 world_centre, double r) const {
        return to_local(node, {circle(world_centre, r, g_.circle_segments)});
    }
    Paths square(int owner, int node, Vec2 world_centre, double half) const {
        // Axis-aligned in the owner's frame, expressed in `node`'s frame.
        Pose po = pose0(owner);
        Path sq;
        for (Vec2 c : {Vec2{-half, -half}, Vec2{half, -half}, Vec2{half, half}, Vec2{-half, half}})
            sq.push_back(world_centre + rotate(c, po.angle));
        return to_local(node, {sq});
    }
    bool includes(int a, int b) const {  // I(a) ⊃ I(b) strictly
        return depth_.l[a] < depth_.l[b] && depth_.h[a] > depth_.h[b];
    }

    void ancestors() {
        ancestor_.assign(n_, std::vector<char>(n_, 0));
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < n_; ++j) ancestor_[i][j] = i != j && includes(j, i);
    }

    void own_ranges() {
        for (int i = 0; i < n_; ++i) {
            int l = depth_.l[i], h = depth_.h[i];
            if (i == an_.chassis && !chassis_.crankshaft) {
                own_[i] = {{z_bottom(l, g_), z_top(l, g_)}, {z_bottom(h, g_), z_top(h, g_)}};
            } else {
                own_[i] = {{z_bottom(l, g_), z_top(h, g_)}};
            }
        }
    }

    void add(int node, FeatureType type, Paths shape, double z0, double z1, int partner = -1) {
        features_[node].push_back({type, std::move(shape), z0, z1, z0, z1, partner});
    }

    void joint_features() {
        const double r = 0.5 * g_.axle_diameter;
        for (const Joint& j : scene_.joints) {
            int a = an_.node_of_part(j.a), b = an_.node_of_part(j.b);
            if (a < 0 || b < 0 || a == b) continue;
            const bool fixed = j.kind == JointKind::Fixed;
            auto shape = [&](int owner, int node, double radius) {
                return fixed ? square(owner, node, j.anchor, radius) : disk(node, j.anchor, radius);
            };
            int owner = a, holed = b;
            if (includes(b, a) || (!includes(a, b) && depth_.l[b] < depth_.l[a]))
                std::swap(owner, holed);
            if (includes(owner, holed)) {
                double z0 = z_bottom(depth_.l[holed], g_) - g_.s,
                       z1 = z_top(depth_.h[holed], g_) + g_.s;
                if (owner == an_.chassis && !chassis_.crankshaft) {
                    z0 = z_top(depth_.l[owner], g_);
                    z1 = z_bottom(depth_.h[owner], g_);
                }
                add(owner, FeatureType::Pin, shape(owner, owner, r), z0, z1, holed);
                features_[owner].back().axle = true;
                add(owner, FeatureType::Bulge, shape(owner, owner, r + g_.hinge_wall), -1e9, 1e9);
                add(holed, FeatureType::Bulge, shape(owner, holed, r + g_.s + g_.hinge_wall), -1e9,
                    1e9);
                add(holed, FeatureType::Hole, shape(owner, holed, r + g_.s), -1e9, 1e9);
            } else {  // layered: a pin from the lower part up through the upper one, with a lip
                double top = z_top(depth_.h[holed], g_), bottom = z_bottom(depth_.l[holed], g_);
                double lip0 = std::max(bottom + 0.5 * (top - bottom), top - g_.lip_height);
                add(owner, FeatureType::Pin, shape(owner, owner, r), z_top(depth_.h[owner], g_),
                    lip0, holed);
                add(owner, FeatureType::Pin, shape(owner, owner, r + g_.lip_extra), lip0, top,
                    holed);
                add(owner, FeatureType::Bulge, shape(owner, owner, r + g_.hinge_wall), -1e9, 1e9);
                add(holed, FeatureType::Bulge,
                    shape(owner, holed, r + g_.lip_extra + g_.s + g_.hinge_wall), -1e9, 1e9);
                add(holed, FeatureType::Hole, shape(owner, holed, r + g_.s), -1e9, lip0 - g_.s);
                add(holed, FeatureType::Hole, shape(owner, holed, r + g_.lip_extra + g_.s),
                    lip0 - g_.s, 1e9);
            }
        }
    }

    // An axle reaches one layer spacing past its partner so that it joins the including part's
    // material there; but a pin of the partner's own, rising from that face to a layered part
    // (a crank pin next to a gear's axle), turns around the axle in the same gap. Where the two
    // would meet, the axle stops at the partner's face and holds it from the other side only.
    void trim_axles() {
        const double r = 0.5 * g_.axle_diameter;
        for (int owner = 0; owner < n_; ++owner)
            for (Feature& axle : features_[owner]) {
                if (!axle.axle) continue;
                const int holed = axle.partner;
                const Vec2 at = apply(pose0(owner), bounds(axle.shape).center());
                const double top = z_top(depth_.h[holed], g_),
                             bottom = z_bottom(depth_.l[holed], g_);
                for (const Feature& pin : features_[holed]) {
                    if (pin.type != FeatureType::Pin) continue;
                    const Bounds2 b = bounds(pin.shape);
                    const double d = distance(apply(pose0(holed), b.center()), at);
                    if (d - 0.5 * b.size().x >= r + g_.clearance) continue;
                    if (pin.z0 >= top - 1e-9) axle.z1 = std::min(axle.z1, top);
                    if (pin.z1 <= bottom + 1e-9) axle.z0 = std::max(axle.z0, bottom);
                }
            }
    }

    // Free assemblies (components of the H graph without the chassis) get fins where they touch
    // parts that are not free.
    void fin_features() {
        std::vector<int> comp(n_, -1);
        for (int s = 0; s < n_; ++s) {
            if (comp[s] >= 0) continue;
            std::vector<int> stack{s};
            while (!stack.empty()) {
                int v = stack.back();
                stack.pop_back();
                if (comp[v] >= 0) continue;
                comp[v] = s;
                for (const Edge& e : an_.edges)
                    if (e.kind == EdgeKind::H && (e.a == v || e.b == v))
                        stack.push_back(e.a == v ? e.b : e.a);
            }
        }
        if (an_.chassis < 0) return;
        auto is_free = [&](int v) { return comp[v] != comp[an_.chassis]; };
        for (const Edge& e : an_.edges) {
            if (e.kind != EdgeKind::C || is_free(e.a) == is_free(e.b)) continue;
            int x = is_free(e.a) ? e.a : e.b, y = x == e.a ? e.b : e.a;
            int slot = -1;  // a layer both parts occupy
            for (int k : {depth_.l[x], depth_.h[x]})
                if (k >= depth_.l[y] && k <= depth_.h[y]) slot = k;
            if (slot < 0) continue;
            const Paths& sx = scene_.parts[part(x)].shape;
            const Paths near = offset(scene_.parts[part(y)].shape, g_.fin_width + 0.6);
            auto poses = densify(relative_track(sim_, part(x), part(y)), shape_radius(near), 1.0);
            Paths ring = difference(offset(sx, g_.fin_width), sx);
            Paths fin = difference(ring, subtract_sweep(ring, near, poses));
            if (area(fin) < 0.5) continue;
            double zc = z_bottom(slot, g_) + 0.5 * g_.t;
            Feature f{FeatureType::Fin,
                      fin,
                      zc - 0.5 * g_.fin_thickness,
                      zc + 0.5 * g_.fin_thickness,
                      zc - 0.5 * g_.fin_thickness - g_.fin_z_clearance,
                      zc + 0.5 * g_.fin_thickness + g_.fin_z_clearance,
                      -1};
            features_[x].push_back(f);
        }
    }

    void breakpoints() {
        std::set<double> z;
        auto put = [&](double v) {
            if (v > -1e8 && v < 1e8) z.insert(std::round(v * 1e6) / 1e6);
        };
        for (int i = 0; i < n_; ++i) {
            for (const Range& r : own_[i]) put(r.z0), put(r.z1);
            for (const Feature& f : features_[i]) put(f.z0), put(f.z1), put(f.cz0), put(f.cz1);
        }
        zs_.assign(z.begin(), z.end());
    }

    bool owns(int i, double z) const {
        for (const Range& r : own_[i])
            if (r.contains(z)) return true;
        return false;
    }

    // The part's material at height z before carving (carving = true: as seen by the parts it
    // carves, where fins count over their wider groove range).
    Paths uncarved(int i, double z, bool carving, bool with_pins) const {
        Paths base;
        if (owns(i, z)) {
            base = i == an_.chassis ? chassis_.outline : scene_.parts[part(i)].shape;
            for (const Feature& f : features_[i])
                if (f.type == FeatureType::Bulge) base = unite(base, f.shape);
        }
        for (const Feature& f : features_[i])
            if (f.type == FeatureType::Fin && z > (carving ? f.cz0 : f.z0) &&
                z < (carving ? f.cz1 : f.z1))
                base = unite(base, f.shape);
        for (const Feature& f : features_[i])
            if (f.type == FeatureType::Hole && z > f.z0 && z < f.z1)
                base = difference(base, f.shape);
        if (with_pins)
            for (const Feature& f : features_[i])
                if (f.type == FeatureType::Pin && z > f.z0 && z < f.z1) base = unite(base, f.shape);
        return base;
    }

    // A crankshaft chassis reaches into the layers between parts: at z0..z1 it must keep the
    // layer spacing s from every part above and below, so it is carved by their material anywhere
    // in (z0 − s, z1 + s), not only at its own height.
    Paths uncarved_near(int j, double z0, double z1) const {
        Paths out;
        for (size_t k = 0; k + 1 < zs_.size(); ++k)
            if (zs_[k + 1] > z0 - g_.s + 1e-9 && zs_[k] < z1 + g_.s - 1e-9)
                out = unite(out, uncarved(j, 0.5 * (zs_[k] + zs_[k + 1]), true, true));
        return out;
    }

    int variant(int j, const Paths& section) {
        if (variants_.empty()) variants_.resize(n_), dilated_.resize(n_);
        auto& vs = variants_[j];
        for (size_t k = 0; k < vs.size(); ++k)
            if (vs[k] == section) return static_cast<int>(k);
        vs.push_back(section);
        dilated_[j].push_back(offset(section, g_.clearance, JoinType::Round, 3.0, 0.02));
        return static_cast<int>(vs.size()) - 1;
    }

    const std::vector<Pose>& poses(int i, int j) {
        auto key = std::make_pair(i, j);
        auto it = poses_.find(key);
        if (it != poses_.end()) return it->second;
        int pi = part(i) < 0 ? kBackground : part(i);
        double r = shape_radius(scene_.parts[part(j)].shape) + g_.fin_width + g_.clearance + 1;
        const std::vector<Pose> all = densify(relative_track(sim_, pi, part(j)), r, g_.sweep_step);
        return poses_.emplace(key, distinct_poses(all, r, g_.sweep_repeat)).first->second;
    }

    struct Cut {
        int j, var;
    };
    // The region j's section variant sweeps relative to i: one union per (i, j, variant), reused
    // by every slab of i it carves (subtracting pose by pose redid it for each slab).
    const Paths& swept(int i, const Cut& c) {
        auto key = std::make_tuple(i, c.j, c.var);
        auto it = swept_.find(key);
        if (it != swept_.end()) return it->second;
        // Only the poses that bring j's section near i's extent matter for carving i.
        const Paths& shape = dilated_[c.j][c.var];
        const Box sb = Box::of(shape), &ib = extent(i);
        std::vector<Pose> near;
        for (const Pose& p : poses(i, c.j))
            if (ib.near(sb.placed(p), 0.1)) near.push_back(p);
        // Every section of i lies in its extent: the sweep matters only there (1 mm of margin
        // keeps the clip's edges off anything the carving meets).
        Bounds2 window = extent_bounds_[i];
        window.min = window.min - Vec2{1, 1}, window.max = window.max + Vec2{1, 1};
        return swept_.emplace(key, sweep_union(shape, near, &window)).first->second;
    }
    // Everything i may ever be made of (its shape, bulges, pins and fins), in its frame.
    const Box& extent(int i) {
        if (extent_.empty()) {
            extent_.resize(n_), extent_bounds_.resize(n_);
            for (int v = 0; v < n_; ++v) {
                Paths all = v == an_.chassis ? chassis_.outline : scene_.parts[part(v)].shape;
                for (const Feature& f : features_[v])
                    all.insert(all.end(), f.shape.begin(), f.shape.end());
                extent_[v] = Box::of(all);
                extent_bounds_[v] = bounds(all);
            }
        }
        return extent_[i];
    }
    // Whether j's section `sj`, at some pose relative to i, comes within the clearance of i's
    // bounds: parts that never come near each other (two bars of a 62-bar scissor on one layer)
    // need no sweep at all, which was most of the carving's time.
    bool may_reach(int i, const Box& target, int j, const Paths& sj) {
        const Box bj = Box::of(sj);
        for (const Pose& p : poses(i, j))
            if (target.near(bj.placed(p), g_.clearance + 0.1)) return true;
        return false;
    }
    Paths carve(int i, const Paths& target, const std::vector<Cut>& cuts, int skip) {
        Paths out = target;
        for (const Cut& c : cuts)
            if (c.j != skip && !out.empty()) out = difference(out, swept(i, c));
        return out;
    }

    // A pin keeps out of its own part's holes: a crank pin drawn closer to the part's axle than
    // the two radii would otherwise reach into the axle's hole (and meet the axle).
    Paths own_holes_cut(int i, const Paths& pin, double z) const {
        Paths out = pin;
        for (const Feature& f : features_[i])
            if (f.type == FeatureType::Hole && z > f.z0 && z < f.z1) out = difference(out, f.shape);
        return out;
    }

    PartSolid solid(int i) {
        PartSolid ps;
        ps.node = i;
        ps.part = part(i);
        ps.name = an_.names[i];
        ps.pose = pose0(i);
        for (const Feature& f : features_[i]) {
            ps.fins += f.type == FeatureType::Fin;
            ps.pins += f.type == FeatureType::Pin;
            ps.holes += f.type == FeatureType::Hole;
        }
        for (size_t k = 0; k + 1 < zs_.size(); ++k) {
            double z0 = zs_[k], z1 = zs_[k + 1], zm = 0.5 * (z0 + z1);
            Paths mine = uncarved(i, zm, false, false);
            std::vector<const Feature*> pins;
            for (const Feature& f : features_[i])
                if (f.type == FeatureType::Pin && zm > f.z0 && zm < f.z1) pins.push_back(&f);
            if (mine.empty() && pins.empty()) {
                if (!ps.slabs.empty()) ps.slabs.push_back({z0, z1, {}});
                continue;
            }
            // Carvers: every other part with material here that does not include this one.
            std::vector<Cut> cuts;
            std::vector<long> key{i, variant_of_own(i, mine)};
            Paths reach_of = mine;
            for (const Feature* p : pins)
                reach_of.insert(reach_of.end(), p->shape.begin(), p->shape.end());
            const Box reach = Box::of(reach_of);
            for (int j = 0; j < n_; ++j) {
                if (j == i || ancestor_[i][j] || j == an_.chassis) continue;
                Paths sj = i == an_.chassis && chassis_.crankshaft ? uncarved_near(j, z0, z1)
                                                                   : uncarved(j, zm, true, true);
                if (sj.empty() || !may_reach(i, reach, j, sj)) continue;
                cuts.push_back({j, variant(j, sj)});
                key.insert(key.end(), {j, cuts.back().var});
            }
            for (const Feature* p : pins) key.push_back(-1 - (p - features_[i].data()));
            Paths section;
            if (auto it = carved_.find(key); it != carved_.end()) {
                section = it->second;
            } else {
                section = carve(i, mine, cuts, -1);
                for (const Feature* p : pins)
                    section =
                        unite(section, carve(i, own_holes_cut(i, p->shape, zm), cuts, p->partner));
                carved_[key] = section;
            }
            // A tiny erosion separates rings that touch at a point (carving leaves such pinches,
            // e.g. two carved sweeps meeting), which would make the mesh non-manifold along the
            // vertical edge through the pinch: touching holes merge, pinched material parts.
            section =
                drop_slivers(separate_touching_vertices(clean(offset(section, -0.003), 0.002)));
            if (!ps.slabs.empty() && ps.slabs.back().section == section && ps.slabs.back().z1 == z0)
                ps.slabs.back().z1 = z1;
            else
                ps.slabs.push_back({z0, z1, section});
        }
        while (!ps.slabs.empty() && ps.slabs.back().section.empty()) ps.slabs.pop_back();
        return ps;
    }
};

}  // namespace

std::vector<PartSolid> build_parts(const Scene& scene, const Simulation& sim, const Analysis& an,
                                   const LayoutGraph& graph, const DepthLayout& depth,
                                   const ChassisShape& chassis, const GeometryParams& params) {
    return Builder(scene, sim, an, graph, depth, chassis, params).run();
}

}  // namespace fab::mechanism
