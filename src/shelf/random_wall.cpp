#include "shelf/random_wall.h"

#include <cmath>
#include <random>

#include "core/error.h"
#include "shelf/synthesis.h"

namespace fab::shelf {
namespace {

class Draw {
  public:
    explicit Draw(std::uint64_t seed) : g_(seed) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(g_); }
    double mm(double lo, double hi) { return std::round(uniform(lo, hi)); }  // whole mm
    int below(int n) { return int(uniform01(g_) * n); }
    bool chance(double p) { return uniform01(g_) < p; }

  private:
    std::mt19937_64 g_;
};

// prefix + number (appended: GCC 12 warns falsely on "literal" + std::to_string).
std::string numbered(const char* prefix, size_t k) {
    std::string s = prefix;
    s += std::to_string(k);
    return s;
}

Box make_box(double x0, double y0, double z0, double dx, double dy, double dz) {
    return {{x0, y0, z0}, {x0 + dx, y0 + dy, z0 + dz}};
}

std::vector<Zone> random_zones(Draw& d, const RandomWallParams& p) {
    std::vector<Zone> zones;
    if (d.chance(p.window_chance)) {
        double w = d.mm(600, 1200), sill = d.mm(800, 1000), top = d.mm(1900, 2200);
        zones.push_back(
            {"window", make_box(d.mm(0, p.wall_width - w), 0, sill, w, 400, top - sill)});
    }
    int sockets = d.below(p.max_sockets + 1);
    for (int k = 0; k < sockets; ++k) {
        double z = d.chance(0.5) ? d.mm(200, 400) : d.mm(1000, 1150);
        zones.push_back({numbered("socket ", size_t(k) + 1),
                         make_box(d.mm(0, p.wall_width - 150), 0, z, 150, 100, 150)});
    }
    int others = d.below(p.max_other_zones + 1);
    for (int k = 0; k < others; ++k) {
        if (d.chance(0.5)) {
            double w = d.mm(500, 1000);
            zones.push_back({numbered("radiator ", size_t(k) + 1),
                             make_box(d.mm(0, p.wall_width - w), 0, 100, w, 150, d.mm(500, 700))});
        } else {
            zones.push_back({numbered("switch ", size_t(k) + 1),
                             make_box(d.mm(0, p.wall_width - 100), 0, 1050, 100, 60, 100)});
        }
    }
    return zones;
}

bool clear_of(const Box& b, const std::vector<Box>& placed, const std::vector<Zone>& zones) {
    for (const Box& o : placed)
        if (overlaps(b, o, 1e-9)) return false;
    for (const Zone& z : zones)
        if (overlaps(b, z.box, 1e-9)) return false;
    return true;
}

// The space a plank under an item needs (its footprint across the plank's width from the wall,
// `clearance` mm deep) is clear, for the new box and for those already placed.
bool slabs_clear(const Box& b, const std::vector<Box>& placed, const std::vector<Zone>& zones,
                 double plank_width, double clearance) {
    auto slab = [&](const Box& o) {
        return Box{{o.min.x, 0, o.min.z - clearance}, {o.max.x, plank_width, o.min.z}};
    };
    if (!clear_of(slab(b), placed, zones)) return false;
    for (const Box& o : placed)
        if (overlaps(slab(o), b, 1e-9)) return false;
    return true;
}

// Rejection sampling; false when the wall filled up before every item found a place.
bool place_items(Draw& d, const RandomWallParams& p, double plank_width,
                 const std::vector<Zone>& zones, std::vector<Box>& out) {
    out.clear();
    const double lowest = 60;  // room for a plank and a short pillar under the item
    for (int k = 0; k < p.items; ++k) {
        bool placed = false;
        for (int attempt = 0; attempt < 400 && !placed; ++attempt) {
            double w = d.mm(p.min_size, p.max_size), h = d.mm(p.min_size, p.max_size);
            double dep = d.mm(p.min_depth, plank_width);
            double x = d.mm(0, p.wall_width - w), z = d.mm(lowest, p.wall_height - h - 20);
            double y = d.chance(0.7) ? 0 : d.mm(0, plank_width - dep);
            Box b = make_box(x, y, z, w, dep, h);
            if (!clear_of(b, out, zones)) continue;
            if (p.slab_clearance > 0 && !slabs_clear(b, out, zones, plank_width, p.slab_clearance))
                continue;
            out.push_back(b);
            placed = true;
        }
        if (!placed) return false;
    }
    return true;
}

}  // namespace

Json random_wall_json(std::uint64_t seed, const RandomWallParams& p) {
    Draw d(seed);
    const double plank_width = 250;
    for (int round = 0; round < 100; ++round) {
        std::vector<Zone> zones = random_zones(d, p);
        std::vector<Box> boxes;
        if (!place_items(d, p, plank_width, zones, boxes)) continue;
        Json items = Json::array(), avoid = Json::array();
        auto vec = [](Vec3 v) { return Json::array({v.x, v.y, v.z}); };
        for (size_t k = 0; k < boxes.size(); ++k) {
            double litres = boxes[k].volume() * 1e-6;
            Json it = {{"name", numbered("i", k + 1)},
                       {"min", vec(boxes[k].min)},
                       {"max", vec(boxes[k].max)}};
            if (k % 2 == 0)
                it["mass_kg"] = std::round(litres * p.item_density_kg_per_litre * 10) / 10;
            items.push_back(it);
        }
        for (const Zone& z : zones)
            avoid.push_back({{"name", z.name}, {"min", vec(z.box.min)}, {"max", vec(z.box.max)}});
        return {{"items", items},
                {"avoid", avoid},
                {"plank", {{"thickness", 18}, {"width", plank_width}}},
                {"stock", {{"length", 2400}, {"kerf", 3}}},
                {"room",
                 {{"min", Json::array({0, 0, 0})},
                  {"max", Json::array({p.wall_width, p.room_depth, p.wall_height})}}},
                {"item_density", p.item_density_kg_per_litre},
                {"seed", seed}};
    }
    throw InputError(numbered("random wall ", seed), "could not place the items");
}

Spec random_wall(std::uint64_t seed, const RandomWallParams& p) {
    return parse_spec(random_wall_json(seed, p), numbered("random wall ", seed));
}

}  // namespace fab::shelf
