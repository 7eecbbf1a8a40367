// A 2D mechanism as drawn by the maker (thesis 2.1.1): parts are polygons with holes in mm,
// placed by a pose, connected by hinges and fixed joints (possibly to the background), driven by
// motors. Read from our JSON format or from an Algodoo scene (algodoo_import.h).
#pragma once
#include <string>
#include <vector>

#include "core/polygon.h"

namespace fab::mechanism {

struct Pose {
    Vec2 position;       // mm, world position of the part's local origin
    double angle = 0.0;  // radians, counter-clockwise
};

inline Vec2 apply(const Pose& p, Vec2 local) {
    return p.position + rotate(local, p.angle);
}
inline Vec2 apply_inverse(const Pose& p, Vec2 world) {
    return rotate(world - p.position, -p.angle);
}
// The pose of b expressed in a's frame: apply(relative(a,b), x) = apply_inverse(a, apply(b, x)).
inline Pose relative(const Pose& a, const Pose& b) {
    return {apply_inverse(a, b.position), b.angle - a.angle};
}
Paths transformed(const Paths& local, const Pose& pose);

struct Part {
    std::string name;
    Paths shape;  // local frame: outer counter-clockwise, holes clockwise; one connected piece
    Pose pose;    // placement at time 0 (also the printed placement)
    bool is_static = false;  // glued to the background: becomes part of the chassis base region
    bool hidden = false;     // simulated but neither analysed nor printed (thesis: hidden driver)
    unsigned collide = 1;    // collision mask: two parts collide iff their masks share a bit
    double density = 1.0;
};

enum class JointKind { Hinge, Fixed };

constexpr int kBackground = -1;

struct Motor {
    bool on = false;
    double speed_deg_s = 0.0;  // counter-clockwise positive, of part a relative to part b
    double max_torque = 1e6;   // simulation units (N·mm at the scene scale)
    // > 0: instead of turning at speed_deg_s, the motor rocks the joint back and forth by this
    // many degrees around its rest angle, once per period (a scene without a motor, driven so
    // its range of motion is sampled).
    double sweep_deg = 0.0;
    double period_s = 4.0;
};

struct Joint {
    JointKind kind = JointKind::Hinge;
    int a = 0;            // part index
    int b = kBackground;  // part index or kBackground
    Vec2 anchor;          // world position at time 0, mm
    Motor motor;
    double axle_diameter = 5.0;  // mm (thesis: 5 mm in practice)
};

struct Scene {
    std::string name;
    std::vector<Part> parts;
    std::vector<Joint> joints;
    double max_time = 10.0;             // s, simulation limit when no configuration recurs
    Vec2 gravity{0, 0};                 // mm/s²
    std::vector<std::string> warnings;  // what the reader could not convert (e.g. springs)
};

// Reads .json, .phn or .phz by extension; validates. Throws InputError naming the file.
Scene read_scene(const std::string& path);
Scene parse_scene_json(const std::string& text, const std::string& file);
// Checks what the pipeline relies on: non-empty, finite numbers, simple polygons (no
// self-intersection), one connected piece per part, joints on existing distinct parts.
void validate_scene(const Scene& scene, const std::string& file);
// Throws InputError unless every coordinate is finite and within 1 km (polygon booleans work on
// integers and refuse larger values; no mechanism is that big).
void check_coordinates(const Paths& shape, const std::string& file, const std::string& where);

int find_part(const Scene& scene, const std::string& name);  // -1 when absent
Bounds2 scene_bounds(const Scene& scene, bool include_hidden = false);

}  // namespace fab::mechanism
