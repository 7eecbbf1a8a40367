#include "mechanism/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/polygon.h"

namespace fab::mechanism {

namespace {

// splitmix64: the same sequence on every platform (std distributions are not portable).
class Rng {
  public:
    explicit Rng(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull) {}
    std::uint64_t next() {
        std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform(double a, double b) {
        return a + (b - a) * static_cast<double>(next() >> 11) * 0x1.0p-53;
    }
    int integer(int a, int b) {
        return a + static_cast<int>(next() % static_cast<std::uint64_t>(b - a + 1));
    }
    bool coin() { return next() & 1; }

  private:
    std::uint64_t s_;
};

// "u3" (GCC 12 warns, wrongly, about literal + std::string temporaries)
std::string numbered(const char* stem, std::size_t k) {
    std::string s = stem;
    s += std::to_string(k);
    return s;
}

Json point(Vec2 p) {
    return Json::array({std::round(p.x * 1e4) / 1e4, std::round(p.y * 1e4) / 1e4});
}

// Accumulates parts and joints; names are prefixed so that sub-mechanisms can be mixed.
struct Builder {
    std::string prefix;
    Json parts = Json::array(), joints = Json::array();

    std::string bar(const std::string& name, Vec2 a, Vec2 b, double width) {
        parts.push_back({{"name", prefix + name},
                         {"bar", {point(a), point(b)}},
                         {"width", width},
                         {"collide", 0}});
        return prefix + name;
    }
    std::string gear(const std::string& name, int teeth, double module, Vec2 c, double angle_deg,
                     int collide) {
        parts.push_back({{"name", prefix + name},
                         {"gear", teeth},
                         {"module", module},
                         {"center", point(c)},
                         {"angle", std::round(angle_deg * 1e4) / 1e4},
                         {"collide", collide}});
        return prefix + name;
    }
    std::string box(const std::string& name, Vec2 size, Vec2 c, bool is_static, int collide) {
        parts.push_back({{"name", prefix + name},
                         {"box", point(size)},
                         {"center", point(c)},
                         {"static", is_static},
                         {"collide", collide}});
        return prefix + name;
    }
    void hinge(const std::string& a, const std::string& b, Vec2 at, double motor_deg_s = 0) {
        Json j = {{"type", "hinge"}, {"a", a}, {"b", b}, {"anchor", point(at)}};
        if (motor_deg_s != 0) j["motor"] = {{"speed", motor_deg_s}};
        joints.push_back(j);
    }
    void fixed(const std::string& a, const std::string& b, Vec2 at) {
        joints.push_back({{"type", "fixed"}, {"a", a}, {"b", b}, {"anchor", point(at)}});
    }
    void merge(const Builder& o) {
        for (const Json& p : o.parts) parts.push_back(p);
        for (const Json& j : o.joints) joints.push_back(j);
    }
};

std::optional<Vec2> circle_intersection(Vec2 p0, double r0, Vec2 p1, double r1, bool upper) {
    const Vec2 d = p1 - p0;
    const double dist = norm(d);
    if (dist <= 0 || dist > r0 + r1 || dist < std::abs(r0 - r1)) return std::nullopt;
    const double a = (r0 * r0 - r1 * r1 + dist * dist) / (2 * dist),
                 h = std::sqrt(std::max(0.0, r0 * r0 - a * a));
    const Vec2 m = p0 + d * (a / dist), n{-d.y / dist, d.x / dist};
    return upper ? m + n * h : m - n * h;
}

double motor_speed(Rng& rng) {
    return (rng.coin() ? 1 : -1) * rng.uniform(60, 150);
}

// A Grashof crank-rocker (the crank is the shortest link and turns fully) on a static base.
void fourbar(Builder& b, Rng& rng, Vec2 o) {
    for (;;) {
        const double ground = rng.uniform(60, 100), crank = rng.uniform(14, 24);
        const double coupler = rng.uniform(ground * 0.8, ground * 1.3),
                     rocker = rng.uniform(ground * 0.6, ground * 1.1);
        const double longest = std::max({ground, coupler, rocker});
        if (crank + longest > ground + coupler + rocker - longest)
            continue;  // Grashof: s + l <= p + q
        const Vec2 o2 = o + Vec2{ground, 0}, a = o + Vec2{0, crank};
        auto c = circle_intersection(a, coupler, o2, rocker, true);
        if (!c) continue;
        const std::string k = b.bar("crank", o, a, 10), cp = b.bar("coupler", a, *c, 8),
                          r = b.bar("rocker", o2, *c, 8);
        b.hinge(k, "background", o, motor_speed(rng));
        b.hinge(k, cp, a);
        b.hinge(cp, r, *c);
        b.hinge(r, "background", o2);
        b.box("base", {ground + 40, 10},
              o + Vec2{0.5 * ground, -std::max(crank, 0.7 * rocker) - 20}, true, 0);
        return;
    }
}

// n scissor cells (2n bars) pinned at their ends and middles, no motor.
void scissor(Builder& b, Rng& rng, int cells) {
    const double w = rng.uniform(30, 50), h = rng.uniform(20, 40), width = rng.uniform(5, 7);
    std::string prev_left, prev_right;  // the bars ending at the current level's left / right end
    for (int c = 0; c < cells; ++c) {
        const double y0 = c * h, y1 = (c + 1) * h;
        const std::string up = b.bar(numbered("u", c), {0, y0}, {w, y1}, width);
        const std::string down = b.bar(numbered("d", c), {w, y0}, {0, y1}, width);
        b.hinge(up, down, {0.5 * w, 0.5 * (y0 + y1)});
        if (c > 0) {
            b.hinge(up, prev_left, {0, y0});
            b.hinge(down, prev_right, {w, y0});
        }
        prev_left = down;  // ends at (0, y1)
        prev_right = up;   // ends at (w, y1)
    }
}

// A line (or zigzag) of meshing gears on axles to the background, the first one driven.
void gears(Builder& b, Rng& rng, int n, bool zigzag) {
    const double module = rng.uniform(2.0, 3.0);
    Vec2 c{0, 0};
    double angle = 0, dir = 0;
    int teeth = rng.integer(12, 28);
    Bounds2 extent;
    for (int i = 0; i < n; ++i) {
        const std::string g = b.gear(numbered("g", i), teeth, module, c, angle, 1);
        b.hinge(g, "background", c, i == 0 ? motor_speed(rng) : 0);
        extent.add(c);
        if (i + 1 == n) break;
        const int next = rng.integer(12, 28);
        const double step = 360.0 / teeth, next_step = 360.0 / next;
        dir = zigzag ? (i % 2 ? -1 : 1) * rng.uniform(20, 50) : 0;
        // Phases (in teeth) at the contact direction add up to one half: a tooth meets a gap.
        const double phase = std::fmod(std::fmod(dir - angle, step) + step, step) / step;
        const double next_angle = dir + 180 - (0.5 - phase) * next_step;
        c = c +
            Vec2{std::cos(deg2rad(dir)), std::sin(deg2rad(dir))} * (0.5 * module * (teeth + next));
        angle = next_angle;
        teeth = next;
    }
    b.box("base", {extent.size().x + 60, 10},
          {extent.center().x, extent.min.y - 0.5 * module * 30 - 15}, true, 0);
}

// A crank, a rod and a slider between two static guides (contacts).
void crank_slider(Builder& b, Rng& rng) {
    const double crank = rng.uniform(15, 30), rod = rng.uniform(2.5, 3.5) * crank;
    const Vec2 a{0, crank};
    const double sx = std::sqrt(rod * rod - crank * crank);
    const std::string k = b.bar("crank", {0, 0}, a, 10), r = b.bar("rod", a, {sx, 0}, 8);
    const std::string s = b.box("slider", {24, 12}, {sx, 0}, false, 1);
    const double span = 2 * crank + 40, mid = 0.5 * (rod - crank + rod + crank);
    b.box("guide_top", {span, 6}, {mid, 9.2}, true, 1);
    b.box("guide_bottom", {span, 6}, {mid, -9.2}, true, 1);
    b.hinge(k, "background", {0, 0}, motor_speed(rng));
    b.hinge(k, r, a);
    b.hinge(r, s, {sx, 0});
}

// A lever on a middle pivot carrying two weights through fixed joints; no motor.
void seesaw(Builder& b, Rng& rng) {
    const double half = rng.uniform(40, 70);
    const std::string lever = b.bar("lever", {-half, 0}, {half, 0}, 8);
    b.hinge(lever, "background", {0, 0});
    for (int s : {-1, 1}) {
        const double size = rng.uniform(10, 16);
        const std::string w = b.box(s < 0 ? "left" : "right", {size, size},
                                    {s * (half - 10), 0.5 * size + 2}, false, 0);
        b.fixed(w, lever, {s * (half - 10), 2});
    }
    b.box("base", {60, 10}, {0, -half * 0.6 - 10}, true, 0);
}

// Watt's six-bar: a crank-rocker whose rocker, at its middle, drives a second rocker through
// another coupler.
void watt(Builder& b, Rng& rng) {
    fourbar(b, rng, {0, 0});
    const Json& rocker = b.parts[b.parts.size() - 2]["bar"];  // rocker: o2 → c
    const Vec2 o2{rocker[0][0].get<double>(), rocker[0][1].get<double>()};
    const Vec2 c{rocker[1][0].get<double>(), rocker[1][1].get<double>()};
    const Vec2 m = (o2 + c) * 0.5;
    const Vec2 o3 = o2 + Vec2{rng.uniform(50, 70), 0};
    const double l2 = distance(m, o3) * rng.uniform(0.7, 0.9),
                 l3 = distance(m, o3) * rng.uniform(0.5, 0.7);
    auto d = circle_intersection(m, l2, o3, l3, true);
    if (!d) return;
    const std::string cp = b.bar("coupler2", m, *d, 8), r = b.bar("rocker2", o3, *d, 8);
    b.hinge(cp, b.prefix + "rocker", m);
    b.hinge(cp, r, *d);
    b.hinge(r, "background", o3);
}

// A crank-rocker whose crank pin also drives a second coupler and rocker on the other side:
// three bars on one pin, the second coupler hinged to the crank or to the first coupler.
void shared_pin(Builder& b, Rng& rng) {
    fourbar(b, rng, {0, 0});
    const Json& crank = b.parts[b.parts.size() - 4]["bar"];  // crank: o → a
    const Vec2 a{crank[1][0].get<double>(), crank[1][1].get<double>()};
    const Vec2 o3{-rng.uniform(60, 90), 0};
    const double l2 = distance(a, o3) * rng.uniform(0.8, 1.0),
                 l3 = distance(a, o3) * rng.uniform(0.6, 0.8);
    auto d = circle_intersection(a, l2, o3, l3, false);
    if (!d) return;
    const std::string cp = b.bar("coupler2", a, *d, 8), r = b.bar("rocker2", o3, *d, 8);
    b.hinge(cp, b.prefix + (rng.coin() ? "crank" : "coupler"), a);
    b.hinge(cp, r, *d);
    b.hinge(r, "background", o3);
}

using Family = std::function<void(Builder&, Rng&)>;

void place_grid(Builder& out, Rng& rng, const std::vector<Family>& pieces, double pitch) {
    const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(pieces.size()))));
    for (size_t k = 0; k < pieces.size(); ++k) {
        Builder sub;
        sub.prefix = numbered("m", k) + "_";
        pieces[k](sub, rng);
        const Vec2 shift{pitch * static_cast<double>(k % columns),
                         pitch * static_cast<double>(k / columns)};
        auto move = [&](Json& p) {
            p = point(Vec2{p[0].get<double>(), p[1].get<double>()} + shift);
        };
        for (Json& p : sub.parts) {
            if (p.contains("bar")) move(p["bar"][0]), move(p["bar"][1]);
            if (p.contains("center")) move(p["center"]);
        }
        for (Json& j : sub.joints) move(j["anchor"]);
        out.merge(sub);
    }
}

const std::map<std::string, Family>& families() {
    static const std::map<std::string, Family> f = {
        {"fourbar",
         [](Builder& b, Rng& r) {
             fourbar(b, r, {0, 0});
         }},
        {"scissor", [](Builder& b, Rng& r) { scissor(b, r, r.integer(2, 5)); }},
        {"scissor_lift", [](Builder& b, Rng& r) { scissor(b, r, r.integer(25, 31)); }},
        {"gear_train", [](Builder& b, Rng& r) { gears(b, r, r.integer(2, 5), false); }},
        {"gear_zigzag", [](Builder& b, Rng& r) { gears(b, r, r.integer(3, 6), true); }},
        {"crank_slider", [](Builder& b, Rng& r) { crank_slider(b, r); }},
        {"seesaw", [](Builder& b, Rng& r) { seesaw(b, r); }},
        {"watt", [](Builder& b, Rng& r) { watt(b, r); }},
        {"shared_pin", [](Builder& b, Rng& r) { shared_pin(b, r); }},
        {"cranks",
         [](Builder& b, Rng& r) {
             const int n = r.integer(2, 5);
             for (int k = 0; k < n; ++k) {
                 const Vec2 o{60.0 * k, 0}, tip = o + Vec2{r.uniform(15, 25), r.uniform(-10, 10)};
                 b.hinge(b.bar(numbered("crank", k), o, tip, 8), "background", o, motor_speed(r));
             }
             b.box("base", {60.0 * n, 10}, {30.0 * (n - 1), -40}, true, 0);
         }},
        {"fourbars",
         [](Builder& b, Rng& r) {
             std::vector<Family> pieces(r.integer(2, 4), [](Builder& s, Rng& q) {
                 fourbar(s, q, {0, 0});
             });
             place_grid(b, r, pieces, 170);
         }},
        {"mix",
         [](Builder& b, Rng& r) {
             static const char* kinds[] = {"fourbar", "gear_train", "crank_slider",
                                           "watt",    "scissor",    "seesaw"};
             std::vector<Family> pieces;
             const int n = r.integer(3, 6);
             for (int k = 0; k < n; ++k) pieces.push_back(families().at(kinds[r.integer(0, 5)]));
             place_grid(b, r, pieces, 220);
         }},
    };
    return f;
}

}  // namespace

const std::vector<std::string>& generator_families() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const auto& [name, f] : families()) v.push_back(name);
        return v;
    }();
    return names;
}

Json generate_scene(const std::string& family, std::uint64_t seed) {
    auto it = families().find(family);
    if (it == families().end())
        throw std::invalid_argument("unknown scene family '" + family + "'");
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the family name
    for (char c : family) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    Rng rng(seed ^ h);
    Builder b;
    it->second(b, rng);
    return {{"name", family + numbered("_", seed)},
            {"simulation", {{"max_time", 4}}},
            {"parts", b.parts},
            {"joints", b.joints}};
}

}  // namespace fab::mechanism
