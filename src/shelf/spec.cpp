#include "shelf/spec.h"

#include <cmath>

#include "core/error.h"
#include "shelf/sag.h"

namespace fab::shelf {
namespace {

constexpr size_t kMaxItems = 300, kMaxZones = 1000;

Vec3 get_vec3(const Json& j, const char* key, const std::string& where, const std::string& file) {
    if (!j.contains(key)) throw InputError(file, where + ": missing '" + key + "'");
    const Json& a = j.at(key);
    if (!a.is_array() || a.size() != 3)
        throw InputError(file, where + ": '" + key + "' must be an array [x, y, z]");
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
        if (!a[k].is_number()) throw InputError(file, where + ": '" + key + "' must hold numbers");
        v[k] = a[k].get<double>();
        if (!std::isfinite(v[k]) || std::abs(v[k]) > 1e6)
            throw InputError(file, where + ": '" + key + "' out of range (|v| <= 1e6 mm)");
    }
    return v;
}

Box get_box(const Json& j, const std::string& where, const std::string& file) {
    if (!j.is_object()) throw InputError(file, where + ": expected an object with min and max");
    Box b{get_vec3(j, "min", where, file), get_vec3(j, "max", where, file)};
    for (int k = 0; k < 3; ++k)
        if (!(b.max[k] > b.min[k]))
            throw InputError(file, where + ": max must exceed min along " + axis_name(k));
    return b;
}

std::string get_name(const Json& j, const std::string& fallback, const std::string& file) {
    if (!j.contains("name")) return fallback;
    if (!j.at("name").is_string()) throw InputError(file, fallback + ": 'name' must be a string");
    std::string n = j.at("name").get<std::string>();
    return n.empty() ? fallback : n;
}

void check_positive(double v, const std::string& what, const std::string& file) {
    if (!(v > 0)) throw InputError(file, "'" + what + "' must be positive");
}

void validate(const Spec& s, const std::string& file) {
    const double t = s.plank.thickness, w = s.plank.width;
    for (size_t i = 0; i < s.items.size(); ++i) {
        const Item& it = s.items[i];
        for (size_t j = i + 1; j < s.items.size(); ++j)
            if (overlaps(it.box, s.items[j].box, 1e-9))
                throw InputError(file,
                                 "items '" + it.name + "' and '" + s.items[j].name + "' overlap");
        for (const Zone& z : s.avoid)
            if (overlaps(it.box, z.box, 1e-9))
                throw InputError(file,
                                 "item '" + it.name + "' is inside avoid zone '" + z.name + "'");
        Vec3 size = it.box.size();
        double shorter = std::min(size.x, size.y), longer = std::max(size.x, size.y);
        if (shorter > w)
            throw InputError(
                file, "item '" + it.name + "' cannot be supported: its footprint (" +
                          std::to_string(int(size.x)) + " x " + std::to_string(int(size.y)) +
                          " mm) is wider than the plank width " + std::to_string(int(w)) + " mm");
        if (longer > s.stock.length)
            throw InputError(file, "item '" + it.name +
                                       "' cannot be supported: it is longer than the " +
                                       std::to_string(int(s.stock.length)) + " mm stock plank");
        if (it.box.min.z < t + 20)
            throw InputError(
                file, "item '" + it.name +
                          "' cannot be supported: it is too low for a plank and a pillar under it "
                          "(bottom at z = " +
                          std::to_string(it.box.min.z) + " mm)");
        if (s.has_room)
            for (int k = 0; k < 3; ++k)
                if (it.box.min[k] < s.room.min[k] - 1e-9 || it.box.max[k] > s.room.max[k] + 1e-9)
                    throw InputError(file, "item '" + it.name + "' is outside the room");
    }
}

}  // namespace

void read_plank_and_stock(const Json& j, const std::string& file, PlankStock& plank, Stock& stock) {
    if (j.contains("plank")) {
        plank.thickness = get_number_or(j["plank"], "thickness", plank.thickness, "plank", file);
        plank.width = get_number_or(j["plank"], "width", plank.width, "plank", file);
    }
    if (j.contains("stock")) {
        stock.length = get_number_or(j["stock"], "length", stock.length, "stock", file);
        stock.kerf = get_number_or(j["stock"], "kerf", stock.kerf, "stock", file);
    }
}

Spec parse_spec(const Json& j, const std::string& file) {
    if (!j.is_object()) throw InputError(file, "expected a JSON object with 'items'");
    Spec s;
    read_plank_and_stock(j, file, s.plank, s.stock);
    if (j.contains("material")) s.material = read_material(j["material"], file);
    s.wood_density = get_number_or(j, "wood_density", s.material.density, "", file);
    s.item_density = get_number_or(j, "item_density", s.item_density, "", file);
    check_positive(s.plank.thickness, "plank.thickness", file);
    check_positive(s.plank.width, "plank.width", file);
    check_positive(s.stock.length, "stock.length", file);
    check_positive(s.wood_density, "wood_density", file);
    check_positive(s.item_density, "item_density", file);
    if (s.stock.kerf < 0 || s.stock.kerf > 50)
        throw InputError(file, "'stock.kerf' must be in [0, 50] mm");
    if (j.contains("room")) {
        s.has_room = true;
        s.room = get_box(j["room"], "room", file);
    }
    if (!j.contains("items") || !j["items"].is_array() || j["items"].empty())
        throw InputError(file, "'items' must be a non-empty array of boxes");
    if (j["items"].size() > kMaxItems || (j.contains("avoid") && j["avoid"].size() > kMaxZones))
        throw InputError(file, "too many boxes (at most 300 items and 1000 avoid zones)");
    for (size_t i = 0; i < j["items"].size(); ++i) {
        const Json& e = j["items"][i];
        Item it;
        it.name = get_name(e, "item " + std::to_string(i), file);
        it.box = get_box(e, "item '" + it.name + "'", file);
        it.mass_kg = get_number_or(e, "mass_kg", mass_from_volume(it.box.volume(), s.item_density),
                                   "items[" + std::to_string(i) + "]", file);
        if (it.mass_kg < 0) throw InputError(file, "item '" + it.name + "': mass_kg must be >= 0");
        s.items.push_back(it);
    }
    if (j.contains("avoid")) {
        if (!j["avoid"].is_array()) throw InputError(file, "'avoid' must be an array of boxes");
        for (size_t i = 0; i < j["avoid"].size(); ++i) {
            Zone z;
            z.name = get_name(j["avoid"][i], "avoid " + std::to_string(i), file);
            z.box = get_box(j["avoid"][i], "avoid zone '" + z.name + "'", file);
            s.avoid.push_back(z);
        }
    }
    validate(s, file);
    return s;
}

Spec read_spec(const std::string& path) {
    return parse_spec(read_json_file(path), path);
}

}  // namespace fab::shelf
