#include "furniture/sheet_nest.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <polyclipping/clipper.hpp>

#include "core/error.h"
#include "core/progress.h"
#include "furniture/nest.h"
#include "furniture/nfp.h"
#include "furniture/random.h"

namespace fab::furniture {

namespace cl = ClipperLib;

namespace {

constexpr double kGrid = 1000;   // grid units per mm (1 µm)
constexpr cl::cInt kSafety = 3;  // grid units the forbidden regions are grown by (rounding)

Path rotated(const Path& p, double degrees) {
    double c = std::cos(deg2rad(degrees)), s = std::sin(deg2rad(degrees));
    if (std::fmod(degrees, 90.0) == 0) {  // exact quarter turns
        const int q = ((int(degrees / 90.0) % 4) + 4) % 4;
        c = q == 0 ? 1 : q == 2 ? -1 : 0;
        s = q == 1 ? 1 : q == 3 ? -1 : 0;
    }
    Path r;
    r.reserve(p.size());
    for (Vec2 v : p) r.push_back({c * v.x - s * v.y, s * v.x + c * v.y});
    return r;
}

cl::Path to_grid(const Path& p) {
    cl::Path r;
    for (Vec2 v : p)
        r.push_back({cl::cInt(std::llround(v.x * kGrid)), cl::cInt(std::llround(v.y * kGrid))});
    return r;
}

IRing to_ring(const cl::Path& p) {
    IRing r;
    for (const cl::IntPoint& v : p) r.push_back({v.X, v.Y});
    return r;
}

cl::Path to_cpath(const IRing& r, IPoint shift = {}) {
    cl::Path p;
    for (IPoint v : r) p.push_back({v.x + shift.x, v.y + shift.y});
    return p;
}

cl::Paths shifted(const cl::Paths& a, cl::cInt dx, cl::cInt dy) {
    cl::Paths r = a;
    for (cl::Path& p : r)
        for (cl::IntPoint& v : p) v.X += dx, v.Y += dy;
    return r;
}

cl::Paths boolean(cl::ClipType op, const cl::Paths& a, const cl::Paths& b) {
    cl::Clipper c;
    c.AddPaths(a, cl::ptSubject, true);
    c.AddPaths(b, cl::ptClip, true);
    cl::Paths out;
    c.Execute(op, out, cl::pftNonZero, cl::pftNonZero);
    return out;
}

cl::Paths grown(const cl::Paths& a, double delta) {
    cl::ClipperOffset o(2.0);
    o.AddPaths(a, cl::jtMiter, cl::etClosedPolygon);
    cl::Paths out;
    o.Execute(out, delta);
    return out;
}

std::int64_t cross(IPoint o, IPoint a, IPoint b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Counter-clockwise convex hull (monotone chain), collinear points dropped.
IRing convex_hull(IRing pts) {
    std::sort(pts.begin(), pts.end(),
              [](IPoint a, IPoint b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    IRing h(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    h.resize(k - 1);
    return h;
}

bool is_convex(const IRing& r) {
    for (size_t k = 0; k < r.size(); ++k)
        if (cross(r[k], r[(k + 1) % r.size()], r[(k + 2) % r.size()]) < 0) return false;
    return true;
}

// The no-fit polygons of the placement outlines: convex pairs as the hull of the vertex
// differences (exact, linear in the products), others by Clipper's Minkowski sum (nfp.h).
class PairNfps {
  public:
    explicit PairNfps(std::vector<IRing> rings)
        : rings_(std::move(rings)),
          once_(new std::once_flag[rings_.size() * rings_.size()]),
          nfps_(rings_.size() * rings_.size()) {
        for (const IRing& r : rings_) convex_.push_back(is_convex(r));
    }
    const Nfp& get(int fixed, int moving) const {
        const size_t k = size_t(fixed) * rings_.size() + size_t(moving);
        std::call_once(once_[k], [&] {
            nfps_[k] = compute(rings_[size_t(fixed)], rings_[size_t(moving)],
                               convex_[size_t(fixed)] && convex_[size_t(moving)]);
        });
        return nfps_[k];
    }

  private:
    static Nfp compute(const IRing& a, const IRing& b, bool convex) {
        if (!convex) return no_fit_polygon(a, b);
        IRing sums;
        sums.reserve(a.size() * b.size());
        for (IPoint p : a)
            for (IPoint q : b) sums.push_back({p.x - q.x, p.y - q.y});
        Nfp n;
        n.rings.push_back(convex_hull(std::move(sums)));
        n.box = ring_box(n.rings[0]);
        return n;
    }
    std::vector<IRing> rings_;
    std::vector<char> convex_;
    std::unique_ptr<std::once_flag[]> once_;
    mutable std::vector<Nfp> nfps_;
};

// A region grown (delta > 0) or shrunk by |delta| mm and simplified so that it still holds the
// region offset by delta - simplify (grown) or lies inside the one offset by delta + simplify.
Paths placement_outline(const Paths& region, double delta, double simplify) {
    const double extra = delta >= 0 ? simplify : -simplify;
    Paths off = offset(region, delta + extra, JoinType::Miter, 2.0);
    Paths out;
    for (const Path& p : off) {
        Path s = simplify > 0 ? douglas_peucker(p, 0.9 * simplify) : p;
        if (s.size() >= 3) out.push_back(s);
    }
    return out;
}

// One part in one allowed rotation.
struct OShape {
    int part = 0;
    double rotation = 0;
    Paths exact;  // rotated about the origin, mm
    Bounds2 box;
    IRing outer;                  // placement outline, grid
    std::vector<cl::Path> holes;  // placement regions of the holes, grid, counter-clockwise
    double area = 0;
};

OShape make_shape(const SheetPart& part, int index, double rotation, const SheetParams& p) {
    OShape o;
    o.part = index;
    o.rotation = rotation;
    for (const Path& r : part.shape) o.exact.push_back(rotated(r, rotation));
    o.box = bounds(o.exact.front());
    o.area = area(o.exact);
    // The outer grown by half the spacing (and a grid step), the largest ring kept (a cavity
    // that closes up is filled: conservative).
    const Paths out = placement_outline({o.exact.front()}, 0.5 * p.spacing + 2 / kGrid, p.simplify);
    size_t big = 0;
    for (size_t k = 1; k < out.size(); ++k)
        if (std::abs(signed_area(out[k])) > std::abs(signed_area(out[big]))) big = k;
    Path ring = is_ccw(out[big]) ? out[big] : reversed(out[big]);
    o.outer = to_ring(to_grid(ring));
    // Many vertices make the pairwise Minkowski sums slow (a gear against a gear): such an
    // outline is placed by its convex hull (the holes stay exact for the parts inside them).
    if (p.hull_above > 0 && int(o.outer.size()) > p.hull_above) o.outer = convex_hull(o.outer);
    if (p.part_in_part)
        for (size_t h = 1; h < o.exact.size(); ++h)
            for (const Path& r : placement_outline({reversed(o.exact[h])},
                                                   -(0.5 * p.spacing + 2 / kGrid), p.simplify))
                if (is_ccw(r) && std::abs(signed_area(r)) > 0) o.holes.push_back(to_grid(r));
    return o;
}

// Reference positions where `moving` (placement outline, counter-clockwise) lies inside `hole`.
cl::Paths hole_fit(const cl::Path& hole, const IRing& moving) {
    const IBox hb = ring_box(to_ring(hole)), mb = ring_box(moving);
    if (mb.x1 - mb.x0 >= hb.x1 - hb.x0 || mb.y1 - mb.y0 >= hb.y1 - hb.y0) return {};
    cl::Path neg;
    for (IPoint v : moving) neg.push_back({-v.x, -v.y});
    cl::Paths sweep;  // where the boundaries meet
    cl::MinkowskiSum(neg, hole, sweep, true);
    // Where the moving outline would hold the hole's first vertex (the hole inside the part).
    sweep.push_back(shifted({neg}, hole[0].X, hole[0].Y)[0]);
    sweep = grown(boolean(cl::ctUnion, sweep, {}), 2.0);
    const cl::Paths inside = shifted({hole}, -moving[0].x, -moving[0].y);
    return boolean(cl::ctDifference, inside, sweep);
}

struct Placed {
    int shape = 0;
    IPoint at;
    int host = -1;
};

struct SheetState {
    int kind = 0;
    std::vector<int> items;  // indices into the placements
};

struct Candidate {
    bool ok = false;
    int shape = 0;
    IPoint at;
    double key_x = 0, key_y = 0;
};

class Placer {
  public:
    Placer(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
           const SheetParams& p)
        : parts_(parts), kinds_(kinds), p_(p) {
        std::vector<IRing> rings;
        for (size_t i = 0; i < parts.size(); ++i) {
            shapes_of_.emplace_back();
            for (double r : parts[i].rotations) {
                shapes_of_.back().push_back(int(shapes_.size()));
                shapes_.push_back(make_shape(parts[i], int(i), r, p));
                rings.push_back(shapes_.back().outer);
            }
        }
        nfps_ = std::make_unique<PairNfps>(rings);
        const size_t n = shapes_.size();
        hole_once_ = std::make_unique<std::once_flag[]>(n * n);
        hole_fits_.resize(n * n);
    }

    const OShape& shape(int s) const { return shapes_[size_t(s)]; }
    double part_area(int part) const { return shapes_[size_t(shapes_of_[size_t(part)][0])].area; }

    // Greedy first fit of the copies in `order` (part indices); empty sheets when a copy fits
    // nowhere or the clock passes `until`.
    SheetLayout place(const std::vector<int>& order, const Stopwatch* clock = nullptr,
                      double until = 1e300) const;

  private:
    const cl::Paths& holes_fit(int fixed, int moving) const {
        const size_t k = size_t(fixed) * shapes_.size() + size_t(moving);
        std::call_once(hole_once_[k], [&] {
            for (const cl::Path& h : shapes_[size_t(fixed)].holes)
                for (cl::Path& r : hole_fit(h, shapes_[size_t(moving)].outer))
                    hole_fits_[k].push_back(r);
        });
        return hole_fits_[k];
    }
    Candidate best_position(const SheetState& sheet, const std::vector<Placed>& placed,
                            int s) const;
    Candidate place_on(const SheetState& sheet, const std::vector<Placed>& placed, int part) const;
    int host_of(const SheetState& sheet, const std::vector<Placed>& placed,
                const Candidate& c) const;

    const std::vector<SheetPart>& parts_;
    const std::vector<SheetKind>& kinds_;
    SheetParams p_;
    std::vector<OShape> shapes_;
    std::vector<std::vector<int>> shapes_of_;
    std::unique_ptr<PairNfps> nfps_;
    std::unique_ptr<std::once_flag[]> hole_once_;
    mutable std::vector<cl::Paths> hole_fits_;
};

// The leftmost, then lowest, reference position of shape `s` on the sheet.
Candidate Placer::best_position(const SheetState& sheet, const std::vector<Placed>& placed,
                                int s) const {
    const OShape& o = shapes_[size_t(s)];
    const SheetKind& k = kinds_[size_t(sheet.kind)];
    const cl::cInt x0 = cl::cInt(std::ceil((p_.margin - o.box.min.x) * kGrid));
    const cl::cInt x1 = cl::cInt(std::floor((k.w - p_.margin - o.box.max.x) * kGrid));
    const cl::cInt y0 = cl::cInt(std::ceil((p_.margin - o.box.min.y) * kGrid));
    const cl::cInt y1 = cl::cInt(std::floor((k.h - p_.margin - o.box.max.y) * kGrid));
    Candidate best;
    if (x1 < x0 || y1 < y0) return best;
    cl::Paths forbidden;
    for (int item : sheet.items) {
        const Placed& q = placed[size_t(item)];
        const Nfp& nfp = nfps_->get(q.shape, s);
        if (nfp.box.x0 + q.at.x > x1 || nfp.box.x1 + q.at.x < x0 || nfp.box.y0 + q.at.y > y1 ||
            nfp.box.y1 + q.at.y < y0)
            continue;
        cl::Paths region;
        for (const IRing& r : nfp.rings) region.push_back(to_cpath(r, q.at));
        const cl::Paths& fits = holes_fit(q.shape, s);
        if (!fits.empty())
            region = boolean(cl::ctDifference, region, shifted(fits, q.at.x, q.at.y));
        forbidden.insert(forbidden.end(), region.begin(), region.end());
    }
    const cl::Paths rect{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
    cl::Paths free = rect;
    if (!forbidden.empty())
        free = boolean(cl::ctDifference, rect,
                       grown(boolean(cl::ctUnion, forbidden, {}), double(kSafety)));
    for (const cl::Path& ring : free)
        for (const cl::IntPoint& v : ring) {
            const double kx = double(v.X) / kGrid + o.box.max.x,
                         ky = double(v.Y) / kGrid + o.box.max.y;
            if (!best.ok || kx < best.key_x - 1e-9 ||
                (kx <= best.key_x + 1e-9 && ky < best.key_y)) {
                best = {true, s, {v.X, v.Y}, kx, ky};
            }
        }
    return best;
}

Candidate Placer::place_on(const SheetState& sheet, const std::vector<Placed>& placed,
                           int part) const {
    Candidate best;
    for (int s : shapes_of_[size_t(part)]) {
        const Candidate c = best_position(sheet, placed, s);
        if (c.ok && (!best.ok || c.key_x < best.key_x - 1e-9 ||
                     (c.key_x <= best.key_x + 1e-9 && c.key_y < best.key_y)))
            best = c;
    }
    return best;
}

int Placer::host_of(const SheetState& sheet, const std::vector<Placed>& placed,
                    const Candidate& c) const {
    for (int item : sheet.items) {
        const Placed& q = placed[size_t(item)];
        const cl::Paths& fits = holes_fit(q.shape, c.shape);
        for (const cl::Path& f : fits)
            if (cl::PointInPolygon({c.at.x - q.at.x, c.at.y - q.at.y}, f) != 0) return item;
    }
    return -1;
}

double remnant_of(const std::vector<Bounds2>& boxes, const SheetKind& k, FreeRect& out) {
    double mx = 0, my = 0;
    for (const Bounds2& b : boxes) mx = std::max(mx, b.max.x), my = std::max(my, b.max.y);
    const FreeRect right{mx, 0, std::max(0.0, k.w - mx), k.h},
        top{0, my, k.w, std::max(0.0, k.h - my)};
    out = right.area() >= top.area() ? right : top;
    return out.area();
}

SheetLayout Placer::place(const std::vector<int>& order, const Stopwatch* clock,
                          double until) const {
    SheetLayout l;
    std::vector<Placed> placed;
    std::vector<SheetState> sheets;
    std::vector<int> used(kinds_.size(), 0);
    for (int part : order) {
        if (clock && clock->seconds() > until) return {};
        Candidate c;
        size_t on = 0;
        for (; on < sheets.size() && !c.ok; ++on) c = place_on(sheets[on], placed, part);
        if (c.ok) {
            --on;
        } else {  // a new sheet: the first kind still available that holds the part
            for (size_t k = 0; k < kinds_.size() && !c.ok; ++k) {
                if (kinds_[k].count >= 0 && used[k] >= kinds_[k].count) continue;
                SheetState fresh{int(k), {}};
                c = place_on(fresh, placed, part);
                if (c.ok) ++used[k], sheets.push_back(fresh), on = sheets.size() - 1;
            }
            if (!c.ok) return {};  // no sheet left for it
        }
        const int host = p_.part_in_part ? host_of(sheets[on], placed, c) : -1;
        sheets[on].items.push_back(int(placed.size()));
        placed.push_back({c.shape, c.at, host});
        const OShape& o = shapes_[size_t(c.shape)];
        l.placements.push_back(
            {part, int(on), o.rotation, {double(c.at.x) / kGrid, double(c.at.y) / kGrid}, host});
    }
    for (const SheetState& s : sheets) l.sheets.push_back(s.kind);
    return l;
}

double parts_area(const std::vector<SheetPart>& parts) {
    double a = 0;
    for (const SheetPart& p : parts) a += p.copies * area(p.shape);
    return a;
}

// Fills in the remnant and usage of a layout.
void finish_layout(SheetLayout& l, const std::vector<SheetPart>& parts,
                   const std::vector<SheetKind>& kinds) {
    if (l.sheets.empty()) return;
    std::vector<Bounds2> last;
    const int back = int(l.sheets.size()) - 1;
    for (const SheetPlacement& pl : l.placements)
        if (pl.sheet == back) last.push_back(bounds(placed_part(parts[size_t(pl.part)], pl)));
    remnant_of(last, kinds[size_t(l.sheets.back())], l.remnant);
    double sheet_area = 0;
    for (int k : l.sheets) sheet_area += kinds[size_t(k)].w * kinds[size_t(k)].h;
    l.usage = parts_area(parts) / sheet_area;
}

// Fewer sheets, then a larger remnant.
bool better(const SheetLayout& a, const SheetLayout& b) {
    if (a.sheets.empty()) return false;
    if (b.sheets.empty()) return true;
    if (a.sheets.size() != b.sheets.size()) return a.sheets.size() < b.sheets.size();
    return a.remnant.area() > b.remnant.area() * (1 + 1e-12);
}

}  // namespace

Paths placed_part(const SheetPart& part, const SheetPlacement& pl) {
    Paths r;
    for (const Path& ring : part.shape) {
        Path q = rotated(ring, pl.rotation);
        for (Vec2& v : q) v = v + pl.translation;
        r.push_back(std::move(q));
    }
    return r;
}

int sheets_by_area(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds) {
    double left = parts_area(parts);
    int n = 0;
    for (const SheetKind& k : kinds)
        for (int c = 0; left > 1e-9 && (k.count < 0 || c < k.count); ++c, ++n) left -= k.w * k.h;
    return n;
}

void check_sheet_parts(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
                       const SheetParams& p) {
    for (const SheetPart& part : parts) {
        bool fits = false;
        for (double r : part.rotations) {
            const Vec2 s = bounds(rotated(part.shape.front(), r)).size();
            for (const SheetKind& k : kinds)
                fits = fits || (s.x + 2 * p.margin <= k.w && s.y + 2 * p.margin <= k.h);
        }
        if (!fits) {
            const Vec2 s = bounds(part.shape.front()).size();
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "part '%s' (%.6g x %.6g mm) fits on no sheet in any allowed rotation "
                          "(margin %.6g mm)",
                          part.name.c_str(), s.x, s.y, p.margin);
            throw InputError(part.file, buf);
        }
    }
}

std::vector<SheetPart> merge_identical(std::vector<SheetPart> parts) {
    // The rings from their bounding box's corner, each from its lowest-leftmost vertex.
    auto canonical = [](const SheetPart& part) {
        const Bounds2 b = bounds(part.shape.front());
        std::vector<std::pair<long long, long long>> key;
        for (const Path& ring : part.shape) {
            size_t first = 0;
            for (size_t k = 1; k < ring.size(); ++k)
                if (ring[k].y < ring[first].y ||
                    (ring[k].y == ring[first].y && ring[k].x < ring[first].x))
                    first = k;
            key.push_back({-1, static_cast<long long>(ring.size())});
            for (size_t k = 0; k < ring.size(); ++k) {
                const Vec2 v = ring[(first + k) % ring.size()] - b.min;
                key.push_back({std::llround(v.x * 1e4), std::llround(v.y * 1e4)});
            }
        }
        return key;
    };
    std::vector<SheetPart> out;
    std::map<std::pair<std::string, std::vector<std::pair<long long, long long>>>, size_t> seen;
    for (SheetPart& p : parts) {
        std::string rot;
        for (double r : p.rotations) rot += std::to_string(r) + ",";
        auto key = std::make_pair(rot, canonical(p));
        auto it = seen.find(key);
        if (it != seen.end()) {
            out[it->second].copies += p.copies;
            continue;
        }
        // The shape from its bounding box's corner: copies drawn anywhere compare equal.
        const Vec2 corner = bounds(p.shape.front()).min;
        for (Path& ring : p.shape)
            for (Vec2& v : ring) v = v - corner;
        seen[key] = out.size();
        out.push_back(std::move(p));
    }
    return out;
}

namespace {

// The copies of a sheet as strip-packing items: a copy with parts in its holes keeps its
// rotation (they travel along); others keep their allowed rotations.
struct StripJob {
    NestInstance inst;
    std::vector<int> item_of;  // per top-level placement index: its item
    std::vector<int> tops;     // top-level placements, in item order
    std::vector<char> kept;    // per item: rotation kept (a host)
};

// The convex hull in mm (monotone chain), counter-clockwise.
Path hull_mm(Path pts) {
    std::sort(pts.begin(), pts.end(),
              [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    auto turn = [](Vec2 o, Vec2 a, Vec2 b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    Path h(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    h.resize(k - 1);
    return h;
}

// The outline the strip engine packs: the part's outer, or its hull when it has many vertices
// (as the placer does; the engine's no-fit polygons grow with the products of vertex counts).
Path engine_outline(const Path& outer, int hull_above) {
    return hull_above > 0 && int(outer.size()) > hull_above ? hull_mm(outer) : outer;
}

StripJob strip_job(const std::vector<SheetPart>& parts, const SheetLayout& l,
                   const std::vector<int>& sheets, double height, int hull_above) {
    StripJob job;
    job.inst.strip_height = height;
    std::vector<char> hosts(l.placements.size(), 0);
    for (const SheetPlacement& pl : l.placements)
        if (pl.host >= 0) hosts[size_t(pl.host)] = 1;
    for (size_t i = 0; i < l.placements.size(); ++i) {
        const SheetPlacement& pl = l.placements[i];
        if (pl.host >= 0 || std::find(sheets.begin(), sheets.end(), pl.sheet) == sheets.end())
            continue;
        NestItem it;
        it.id = int(job.tops.size());
        const SheetPart& part = parts[size_t(pl.part)];
        if (hosts[i]) {
            it.shape = engine_outline(rotated(part.shape.front(), pl.rotation), hull_above);
            it.orientations = {0.0};
            job.kept.push_back(1);
        } else {
            it.shape = engine_outline(part.shape.front(), hull_above);
            it.orientations = part.rotations;
            job.kept.push_back(0);
        }
        job.inst.items.push_back(std::move(it));
        job.tops.push_back(int(i));
    }
    return job;
}

// The layout with the placements of `sheets` replaced by the strip engine's packing onto
// `target`, when its length fits the sheet; false otherwise.
bool repack(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
            SheetLayout& l, const std::vector<int>& sheets, int target, const SheetParams& p,
            double seconds) {
    // The engine's move budget (its repeatable mode) did not always end on small instances:
    // it runs on the clock only, so repeatable runs go without it.
    if (p.max_orders >= 0) return false;
    const SheetKind& k = kinds[size_t(l.sheets[size_t(target)])];
    StripJob job = strip_job(parts, l, sheets, k.h - 2 * p.margin, p.hull_above);
    if (job.tops.empty()) return false;
    NestParams np;
    np.seconds = seconds;
    np.spacing = p.spacing;
    np.seed = p.seed;
    np.chains = p.chains;
    NestResult r;
    try {
        r = nest(job.inst, np);
    } catch (const InputError&) {
        return false;  // e.g. a part taller than the strip in its kept rotation
    }
    if (r.length > k.w - 2 * p.margin) return false;
    SheetLayout out = l;
    const Vec2 m{p.margin, p.margin};
    for (size_t j = 0; j < r.placements.size(); ++j) {
        const NestPlacement& np2 = r.placements[j];
        const int i = job.tops[size_t(np2.item)];
        SheetPlacement& host = out.placements[size_t(i)];
        const Vec2 old = host.translation, now = np2.translation + m;
        if (!job.kept[size_t(np2.item)]) host.rotation = np2.rotation;
        host.translation = now;
        host.sheet = target;
        for (SheetPlacement& child : out.placements)
            if (child.host == i)
                child.translation = child.translation - old + now, child.sheet = target;
    }
    // Sheets emptied by the repack are dropped (only the last ones are ever repacked).
    int last = 0;
    for (const SheetPlacement& pl : out.placements) last = std::max(last, pl.sheet);
    out.sheets.resize(size_t(last) + 1);
    l = std::move(out);
    return true;
}

// The strip engine on the last sheets: first the last two onto one (a sheet fewer), then the
// last alone (its parts further left: a larger remnant). Kept when it checks and is better.
void strip_finish(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
                  SheetLayout& best, const SheetParams& p, const Stopwatch& sw) {
    for (int step = 0; step < 2; ++step) {
        const int n = int(best.sheets.size());
        if (step == 0 && n < 2) continue;
        const double left = std::max(0.0, 0.97 * p.seconds - sw.seconds());
        if (p.max_orders < 0 && left < 0.5) return;
        const std::vector<int> sheets =
            step == 0 ? std::vector<int>{n - 2, n - 1} : std::vector<int>{n - 1};
        SheetLayout t = best;
        if (!repack(parts, kinds, t, sheets, sheets.front(), p, step == 0 ? left / 2 : left))
            continue;
        finish_layout(t, parts, kinds);
        if (better(t, best) && check_sheet_layout(parts, kinds, t, p).ok()) {
            t.repacked = best.repacked + int(sheets.size());
            best = std::move(t);
        }
    }
}

}  // namespace

SheetLayout nest_sheets(const std::vector<SheetPart>& parts, const std::vector<SheetKind>& kinds,
                        const SheetParams& p, const SheetProgress& progress) {
    Stopwatch sw;
    check_sheet_parts(parts, kinds, p);
    const Placer placer(parts, kinds, p);
    std::vector<int> start;
    for (size_t i = 0; i < parts.size(); ++i)
        for (int c = 0; c < parts[i].copies; ++c) start.push_back(int(i));
    if (start.empty()) throw InputError("", "no part to nest");
    std::stable_sort(start.begin(), start.end(),
                     [&](int a, int b) { return placer.part_area(a) > placer.part_area(b); });
    const bool repeatable = p.max_orders >= 0;
    const double search_until = (p.strip_engine ? 0.7 : 0.98) * p.seconds;
    const int chains = std::max(1, p.chains);
    std::vector<SheetLayout> found(static_cast<size_t>(chains));
    std::mutex mutex;
    long orders = 0;
    tbb::parallel_for(0, chains, [&](int c) {
        Rng rng(derive_seed(p.seed, std::uint64_t(c)));
        std::vector<int> cur = start;
        SheetLayout cur_l = placer.place(cur);
        finish_layout(cur_l, parts, kinds);
        SheetLayout best = cur_l;
        const int n = int(cur.size());
        for (long k = 1; n > 1 && (repeatable ? k < p.max_orders : sw.seconds() < search_until);
             ++k) {
            std::vector<int> order = cur;
            const int moves = 1 + rng.below(2);
            for (int m = 0; m < moves; ++m) {
                const int a = rng.below(n), b = rng.below(n);
                if (rng.below(2)) {
                    std::swap(order[size_t(a)], order[size_t(b)]);
                } else {
                    const int v = order[size_t(a)];
                    order.erase(order.begin() + a);
                    order.insert(order.begin() + b, v);
                }
            }
            if (order == cur) continue;
            SheetLayout l = placer.place(order, repeatable ? nullptr : &sw, search_until);
            finish_layout(l, parts, kinds);
            {
                std::lock_guard<std::mutex> lock(mutex);
                ++orders;
            }
            if (better(cur_l, l)) continue;  // worse: stay
            cur = std::move(order);
            cur_l = std::move(l);
            if (better(cur_l, best)) {
                best = cur_l;
                if (progress) {
                    std::lock_guard<std::mutex> lock(mutex);
                    progress(sw.seconds(), int(best.sheets.size()), best.remnant.area());
                }
            }
        }
        found[size_t(c)] = std::move(best);
    });
    SheetLayout best = found[0];
    for (const SheetLayout& l : found)
        if (better(l, best)) best = l;
    if (best.sheets.empty()) throw InputError("", "the parts need more sheets than are available");
    best.orders = orders + chains;
    if (p.strip_engine) strip_finish(parts, kinds, best, p, sw);
    best.seconds = sw.seconds();
    return best;
}

SheetCheck check_sheet_layout(const std::vector<SheetPart>& parts,
                              const std::vector<SheetKind>& kinds, const SheetLayout& l,
                              const SheetParams& p) {
    SheetCheck c;
    std::vector<int> count(parts.size(), 0);
    std::vector<Paths> placed;
    std::vector<Bounds2> box;
    for (const SheetPlacement& pl : l.placements) {
        ++count[size_t(pl.part)];
        placed.push_back(placed_part(parts[size_t(pl.part)], pl));
        box.push_back(bounds(placed.back()));
        const SheetKind& k = kinds[size_t(l.sheets[size_t(pl.sheet)])];
        const double eps = 1e-6;
        if (box.back().min.x < p.margin - eps || box.back().min.y < p.margin - eps ||
            box.back().max.x > k.w - p.margin + eps || box.back().max.y > k.h - p.margin + eps)
            ++c.outside;
    }
    for (size_t i = 0; i < parts.size(); ++i) c.missing += count[i] != parts[i].copies;
    const double s = p.spacing;
    for (size_t a = 0; a < placed.size(); ++a)
        for (size_t b = a + 1; b < placed.size(); ++b) {
            if (l.placements[a].sheet != l.placements[b].sheet) continue;
            if (box[a].max.x + s <= box[b].min.x || box[b].max.x + s <= box[a].min.x ||
                box[a].max.y + s <= box[b].min.y || box[b].max.y + s <= box[a].min.y)
                continue;
            const double tol = 1e-9 * std::min(area(placed[a]), area(placed[b]));
            if (std::abs(area(intersection(placed[a], placed[b]))) > tol) {
                ++c.overlapping_pairs;
                continue;
            }
            if (s > 0) {
                // Grown by a little less than half the spacing (round joins): the chords stay
                // inside the true offsets, the rounding of the output is allowed for.
                const double d = 0.5 * s - 1e-4;
                const Paths ga = offset(placed[a], d, JoinType::Round, 3.0, 1e-3 * s);
                const Paths gb = offset(placed[b], d, JoinType::Round, 3.0, 1e-3 * s);
                if (std::abs(area(intersection(ga, gb))) > tol) ++c.too_close_pairs;
            }
        }
    return c;
}

}  // namespace fab::furniture
