#include "slicer/gap_fill.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fab::slicer {

double polyline_length(const Path& p) {
    double l = 0;
    for (size_t k = 1; k < p.size(); ++k) l += distance(p[k - 1], p[k]);
    return l;
}

namespace {
// Point at arc length `s` along an open polyline.
Vec2 at_length(const Path& p, double s) {
    for (size_t k = 1; k < p.size(); ++k) {
        double l = distance(p[k - 1], p[k]);
        if (s <= l || k + 1 == p.size())
            return l > 0 ? p[k - 1] + (p[k] - p[k - 1]) * std::min(1.0, s / l) : p[k];
        s -= l;
    }
    return p.back();
}

}  // namespace

// The middle line of an elongated ring: its two ends are the farthest pair of vertices (two
// sweeps), its two sides are walked at the same fraction of their lengths and averaged.
Path strip_midline(const Path& ring) {
    size_t n = ring.size();
    if (n < 3) return {};
    auto farthest = [&](size_t from) {
        size_t best = from;
        double bd = -1;
        for (size_t k = 0; k < n; ++k)
            if (double d = distance(ring[from], ring[k]); d > bd) bd = d, best = k;
        return best;
    };
    size_t a = farthest(0), b = farthest(a);
    Path side1, side2;
    for (size_t k = a;; k = (k + 1) % n) {
        side1.push_back(ring[k]);
        if (k == b) break;
    }
    for (size_t k = a;; k = (k + n - 1) % n) {
        side2.push_back(ring[k]);
        if (k == b) break;
    }
    double l1 = polyline_length(side1), l2 = polyline_length(side2);
    int samples = std::clamp(int(std::max(l1, l2) / 0.25), 2, 4000);
    Path mid;
    for (int i = 0; i <= samples; ++i) {
        double f = double(i) / samples;
        mid.push_back((at_length(side1, f * l1) + at_length(side2, f * l2)) * 0.5);
    }
    return douglas_peucker(mid, 0.01, false);
}

namespace {

double distance_to_rings(const PolygonWithHoles& part, Vec2 q) {
    double best = std::numeric_limits<double>::max();
    auto ring = [&](const Path& r) {
        for (size_t k = 0; k < r.size(); ++k) {
            Vec2 a = r[k], d = r[(k + 1) % r.size()] - a;
            double l2 = dot(d, d);
            double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
            best = std::min(best, distance(q, a + d * t));
        }
    };
    ring(part.outer);
    for (const Path& h : part.holes) ring(h);
    return best;
}

// The middle of a ring-shaped gap (around a hole): each point of the outer ring paired with
// the nearest point of the holes.
Path ring_midline(const PolygonWithHoles& part) {
    Path mid;
    const Path& o = part.outer;
    double len = 0;
    for (size_t k = 0; k < o.size(); ++k) len += distance(o[k], o[(k + 1) % o.size()]);
    int samples = std::clamp(int(len / 0.25), 8, 8000);
    Path outer_closed = o;
    outer_closed.push_back(o.front());
    for (int i = 0; i < samples; ++i) {
        Vec2 q = at_length(outer_closed, len * i / samples);
        Vec2 best = q;
        double bd = std::numeric_limits<double>::max();
        for (const Path& h : part.holes)
            for (size_t k = 0; k < h.size(); ++k) {
                Vec2 a = h[k], d = h[(k + 1) % h.size()] - a;
                double l2 = dot(d, d);
                double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
                Vec2 c = a + d * t;
                if (double dd = distance(q, c); dd < bd) bd = dd, best = c;
            }
        mid.push_back((q + best) * 0.5);
    }
    mid.push_back(mid.front());
    return douglas_peucker(mid, 0.01, false);
}

}  // namespace

Paths gap_regions(const Paths& gaps, const GapFillParams& p) {
    if (gaps.empty()) return {};
    Paths thin_enough = offset(offset(gaps, -p.min_width / 2), p.min_width / 2);
    Paths too_wide = offset(offset(gaps, -p.max_width / 2), p.max_width / 2);
    return too_wide.empty() ? thin_enough : difference(thin_enough, too_wide);
}

std::vector<ExtrusionPath> gap_fill(const Paths& gaps, const GapFillParams& p) {
    std::vector<ExtrusionPath> out;
    const double round_ends = p.height * (1 - kPi / 4);
    for (const PolygonWithHoles& part : to_polygons(gap_regions(gaps, p))) {
        Path mid = part.holes.empty() ? strip_midline(part.outer) : ring_midline(part);
        if (mid.size() < 2 || polyline_length(mid) < p.min_width) continue;
        // resample so that the width can follow the thickness
        Path line{mid.front()};
        for (size_t k = 1; k < mid.size(); ++k) {
            double l = distance(mid[k - 1], mid[k]);
            int n = std::max(1, int(std::ceil(l / 0.2)));
            for (int i = 1; i <= n; ++i)
                line.push_back(mid[k - 1] + (mid[k] - mid[k - 1]) * (double(i) / n));
        }
        std::vector<double> t(line.size());
        for (size_t k = 0; k < line.size(); ++k)
            t[k] = std::clamp(2 * distance_to_rings(part, line[k]), 0.0, p.max_width);
        // the distance to the sides underestimates the thickness where the middle line is
        // off-centre or the gap bends: scale the profile so that the beads hold the gap's area
        double integral = 0;
        for (size_t k = 1; k < line.size(); ++k)
            integral += distance(line[k - 1], line[k]) * 0.5 * (t[k - 1] + t[k]);
        double part_area = std::abs(signed_area(part.outer));
        for (const Path& h : part.holes) part_area -= std::abs(signed_area(h));
        if (integral > 0) {
            double scale = std::clamp(part_area / integral, 0.8, 1.25);
            for (double& x : t) x = std::min(x * scale, p.max_width);
        }
        // stretches of similar thickness, one path each
        size_t start = 0;
        while (start + 1 < line.size()) {
            size_t end = start + 1;
            double t0 = 0.5 * (t[start] + t[start + 1]);
            while (end + 1 < line.size() && std::abs(0.5 * (t[end] + t[end + 1]) - t0) < 0.04)
                ++end;
            double len = 0, tl = 0;
            for (size_t k = start; k < end; ++k) {
                double l = distance(line[k], line[k + 1]);
                len += l;
                tl += l * 0.5 * (t[k] + t[k + 1]);
            }
            double thick = len > 0 ? tl / len : 0;
            if (thick >= p.min_width && len > 1e-6) {
                ExtrusionPath e;
                e.polyline.assign(line.begin() + long(start), line.begin() + long(end) + 1);
                e.role = Role::GapFill;
                e.extruder = p.extruder;
                e.height = p.height;
                e.width = thick + round_ends;  // spacing = thickness: the section fills the gap
                out.push_back(std::move(e));
            }
            start = end;
        }
    }
    return out;
}

}  // namespace fab::slicer
