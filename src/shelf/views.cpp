#include "shelf/views.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace fab::shelf {
namespace {

const Rgb kHorizontal{222, 184, 135}, kVertical{170, 125, 80}, kItem{120, 165, 225},
    kAvoid{235, 120, 120}, kEdge{60, 45, 30}, kItemEdge{40, 70, 140}, kAvoidEdge{180, 30, 30},
    kFrame{200, 200, 200};

struct Drawn {
    Box box;
    Rgb fill, edge;
};

void fill_convex(Image& img, const std::vector<Vec2>& poly, Rgb c) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (Vec2 p : poly)
        x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
        y1 = std::max(y1, p.y);
    double area = 0;
    for (size_t i = 0; i < poly.size(); ++i) area += cross(poly[i], poly[(i + 1) % poly.size()]);
    double sign = area >= 0 ? 1 : -1;
    for (int y = std::max(0, int(std::floor(y0)));
         y <= std::min(img.height - 1, int(std::ceil(y1))); ++y)
        for (int x = std::max(0, int(std::floor(x0)));
             x <= std::min(img.width - 1, int(std::ceil(x1))); ++x) {
            Vec2 q{x + 0.5, y + 0.5};
            bool in = true;
            for (size_t i = 0; i < poly.size() && in; ++i)
                if (sign * cross(poly[(i + 1) % poly.size()] - poly[i], q - poly[i]) < 0)
                    in = false;
            if (in) img.set(x, y, c);
        }
}

void outline(Image& img, const std::vector<Vec2>& poly, Rgb c) {
    for (size_t i = 0; i < poly.size(); ++i) {
        Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        img.line(a.x, a.y, b.x, b.y, c);
    }
}

// Maps scene points to one panel of the picture.
struct Panel {
    int ox = 0, oy = 0, size = 400;
    double scale = 1;
    Vec2 lo;
    Vec2 to_px(Vec2 p) const {
        return {ox + 10 + (p.x - lo.x) * scale, oy + size - 10 - (p.y - lo.y) * scale};
    }
};

Panel fit(const std::vector<Vec2>& pts, int ox, int oy, int size) {
    Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (Vec2 p : pts)
        lo.x = std::min(lo.x, p.x), lo.y = std::min(lo.y, p.y), hi.x = std::max(hi.x, p.x),
        hi.y = std::max(hi.y, p.y);
    Panel pn;
    pn.ox = ox, pn.oy = oy, pn.size = size;
    double span = std::max({hi.x - lo.x, hi.y - lo.y, 1.0});
    pn.scale = (size - 20) / span;
    pn.lo = lo - Vec2{(span - (hi.x - lo.x)) / 2, (span - (hi.y - lo.y)) / 2};
    return pn;
}

// Orthographic view: screen axes (u, v) and depth axis d pointing away from the viewer.
void ortho(Image& img, const std::vector<Drawn>& all, int u, int v, int d, double dsign, int ox,
           int oy, int size) {
    std::vector<Vec2> pts;
    for (const Drawn& b : all)
        pts.push_back({b.box.min[u], b.box.min[v]}), pts.push_back({b.box.max[u], b.box.max[v]});
    Panel pn = fit(pts, ox, oy, size);
    std::vector<const Drawn*> order;
    for (const Drawn& b : all) order.push_back(&b);
    std::stable_sort(order.begin(), order.end(), [&](const Drawn* a, const Drawn* b) {
        return dsign * a->box.center()[d] > dsign * b->box.center()[d];  // far first
    });
    for (const Drawn* b : order) {
        std::vector<Vec2> q = {
            pn.to_px({b->box.min[u], b->box.min[v]}), pn.to_px({b->box.max[u], b->box.min[v]}),
            pn.to_px({b->box.max[u], b->box.max[v]}), pn.to_px({b->box.min[u], b->box.max[v]})};
        fill_convex(img, q, b->fill);
        outline(img, q, b->edge);
    }
}

Rgb shade(Rgb c, double f) {
    return {std::uint8_t(std::clamp(c.r * f, 0.0, 255.0)),
            std::uint8_t(std::clamp(c.g * f, 0.0, 255.0)),
            std::uint8_t(std::clamp(c.b * f, 0.0, 255.0))};
}

// Oblique parallel projection seen from the front-right-above, painter's order.
void perspective(Image& img, const std::vector<Drawn>& all, int ox, int oy, int size) {
    const double cy = std::cos(deg2rad(35)), sy = std::sin(deg2rad(35)), el = std::sin(deg2rad(25));
    auto proj = [&](Vec3 p) { return Vec2{p.x * cy + p.y * sy, p.z + (p.y * cy - p.x * sy) * el}; };
    auto depth = [&](Vec3 p) { return p.y * cy - p.x * sy - p.z * 0.2; };  // larger = farther
    std::vector<Vec2> pts;
    for (const Drawn& b : all)
        for (int k = 0; k < 8; ++k)
            pts.push_back(
                proj({k & 1 ? b.box.max.x : b.box.min.x, k & 2 ? b.box.max.y : b.box.min.y,
                      k & 4 ? b.box.max.z : b.box.min.z}));
    Panel pn = fit(pts, ox, oy, size);
    std::vector<const Drawn*> order;
    for (const Drawn& b : all) order.push_back(&b);
    std::stable_sort(order.begin(), order.end(), [&](const Drawn* a, const Drawn* b) {
        return depth(a->box.center()) > depth(b->box.center());
    });
    for (const Drawn* b : order) {
        const Vec3 lo = b->box.min, hi = b->box.max;
        auto P = [&](double x, double y, double z) { return pn.to_px(proj({x, y, z})); };
        // Visible faces from the front-right-above: front (y = min), right (x = max), top (z =
        // max).
        std::vector<std::pair<std::vector<Vec2>, double>> faces = {
            {{P(lo.x, lo.y, lo.z), P(hi.x, lo.y, lo.z), P(hi.x, lo.y, hi.z), P(lo.x, lo.y, hi.z)},
             0.95},
            {{P(hi.x, lo.y, lo.z), P(hi.x, hi.y, lo.z), P(hi.x, hi.y, hi.z), P(hi.x, lo.y, hi.z)},
             0.75},
            {{P(lo.x, lo.y, hi.z), P(hi.x, lo.y, hi.z), P(hi.x, hi.y, hi.z), P(lo.x, hi.y, hi.z)},
             1.1}};
        for (auto& [f, k] : faces) {
            fill_convex(img, f, shade(b->fill, k));
            outline(img, f, b->edge);
        }
    }
}

}  // namespace

Image render_views(const Shelf& s, int n) {
    Image img(2 * n, 2 * n, {255, 255, 255});
    std::vector<Drawn> all;
    for (const Zone& z : s.avoid) all.push_back({z.box, kAvoid, kAvoidEdge});
    for (const Item& it : s.items) all.push_back({it.box, kItem, kItemEdge});
    for (const Plank& p : s.planks)
        all.push_back({plank_box(p, s.plank), p.horizontal() ? kHorizontal : kVertical, kEdge});
    ortho(img, all, 0, 2, 1, 1, 0, 0, n);   // front: x right, z up, looking along +y
    ortho(img, all, 1, 2, 0, -1, n, 0, n);  // side: y right, z up, looking along -x
    ortho(img, all, 0, 1, 2, -1, 0, n, n);  // top: x right, y up, looking down
    perspective(img, all, n, n, n);
    img.line(n, 0, n, 2 * n, kFrame);
    img.line(0, n, 2 * n, n, kFrame);
    return img;
}

}  // namespace fab::shelf
