// The shelf as plain values (thesis 3.2.2, "Notations"): planks are axis-aligned boxes of fixed
// thickness and width whose centre and length vary; U(S) stacks (x, y, z, length) of every plank.
// Joints record the connections the snapping made; constraints are the linear equalities that
// keep them during editing; items are the boxes to hold and avoid zones the boxes to keep clear.
#pragma once
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "core/vec.h"

namespace fab::shelf {

enum class Orientation { Horizontal, Vertical };

// An axis-aligned box in mm.
struct Box {
    Vec3 min, max;
    Vec3 center() const { return (min + max) * 0.5; }
    Vec3 size() const { return max - min; }
    double volume() const {
        Vec3 s = size();
        return s.x * s.y * s.z;
    }
};

// Strict overlap: the boxes share a volume thicker than `tol` along every axis (touching faces
// do not count).
inline bool overlaps(const Box& a, const Box& b, double tol = 0.01) {
    for (int k = 0; k < 3; ++k)
        if (std::min(a.max[k], b.max[k]) - std::max(a.min[k], b.min[k]) <= tol) return false;
    return true;
}

struct Item {
    std::string name;
    Box box;
    double mass_kg = 0;  // resolved by parse_spec (from volume and density when not given)
};

struct Zone {
    std::string name;
    Box box;
};

struct PlankStock {
    double thickness = 18;  // mm
    double width = 250;     // mm
};

struct Stock {
    double length = 2400;  // mm, the planks sold by the hardware store
    double kerf = 3;       // mm lost per saw cut
};

// A plank: horizontal planks have thickness along z, width along width_axis (x or y) and their
// length along the other horizontal axis; vertical planks have their length along z, width along
// width_axis and thickness along the other horizontal axis.
struct Plank {
    int id = 0;
    Orientation orientation = Orientation::Horizontal;
    int width_axis = 1;  // 0 = x, 1 = y
    Vec3 center;
    double length = 0;

    int length_axis() const { return orientation == Orientation::Vertical ? 2 : 1 - width_axis; }
    int thickness_axis() const { return orientation == Orientation::Vertical ? 1 - width_axis : 2; }
    bool horizontal() const { return orientation == Orientation::Horizontal; }
};

// Kinds of connection made by snapping (3.3.2).
enum class JointKind {
    Rest,   // `upper` (horizontal) rests on top of `lower` (vertical) at its end `side`
    Stand,  // `upper` (vertical) stands on top of `lower` (horizontal); lower = -1: on the floor
    Butt,   // `upper`'s end `side` touches the side face of `lower`, both horizontal, same level
};

struct Joint {
    JointKind kind = JointKind::Rest;
    int upper = -1, lower = -1;  // plank indices (-1 = floor)
    int side = 0;                // +1/-1: which end of the horizontal plank (Rest, Butt)
    bool flush = false;          // Stand: the vertical is flush with an end/face of `lower`
    int flush_axis = 0, flush_side = 0;
    double overhang = 0;  // Rest: the plank end sticks out this far past the vertical (mm)
};

// A linear equality sum(coef * U[var]) = rhs over U(S); var = 4 * plank + (0 x, 1 y, 2 z, 3
// length).
struct LinearConstraint {
    std::vector<std::pair<int, double>> terms;
    double rhs = 0;
    std::string kind;
};

// The wood of the planks (defaults and their sources in shelf/sag.h).
struct Material {
    std::string name = "pine";
    double modulus_mpa = 9000;  // E along the grain (N/mm^2)
    double density = 0.5;       // g/cm^3
    double limit_ratio = 360;   // allowed deflection = span / limit_ratio
};

struct Shelf {
    PlankStock plank;
    Stock stock;
    std::vector<Item> items;
    std::vector<Zone> avoid;
    bool has_room = false;
    Box room;
    std::vector<Plank> planks;
    std::vector<Joint> joints;
    std::vector<int> item_plank;  // per item, the plank it rests on (-1 = none yet)
    std::vector<LinearConstraint> constraints;
    double wood_density = 0.5;  // g/cm^3
    Material material;
};

inline int var_index(int plank, int k) {
    return 4 * plank + k;
}

// The box a plank occupies.
inline Box plank_box(const Plank& p, const PlankStock& s) {
    Vec3 half;
    half[p.length_axis()] = p.length / 2;
    half[p.width_axis] = s.width / 2;
    half[p.thickness_axis()] = s.thickness / 2;
    return {p.center - half, p.center + half};
}

// U(S) and back.
inline std::vector<double> state_vector(const Shelf& s) {
    std::vector<double> u(4 * s.planks.size());
    for (size_t i = 0; i < s.planks.size(); ++i) {
        for (int k = 0; k < 3; ++k) u[4 * i + k] = s.planks[i].center[k];
        u[4 * i + 3] = s.planks[i].length;
    }
    return u;
}
inline void set_state(Shelf& s, const std::vector<double>& u) {
    for (size_t i = 0; i < s.planks.size(); ++i) {
        for (int k = 0; k < 3; ++k) s.planks[i].center[k] = u[4 * i + k];
        s.planks[i].length = u[4 * i + 3];
    }
}

// A face coordinate of a plank as a linear expression over U(S): coordinate of the face on
// `side` (+1 max, -1 min) along `axis`, as terms + constant.
struct LinearExpr {
    std::vector<std::pair<int, double>> terms;
    double constant = 0;
    double eval(const std::vector<double>& u) const {
        double v = constant;
        for (auto [i, c] : terms) v += c * u[i];
        return v;
    }
};
inline LinearExpr face_expr(const Plank& p, int index, const PlankStock& s, int axis, int side) {
    LinearExpr e;
    e.terms.push_back({var_index(index, axis), 1.0});
    if (axis == p.length_axis())
        e.terms.push_back({var_index(index, 3), 0.5 * side});
    else
        e.constant = 0.5 * side * (axis == p.width_axis ? s.width : s.thickness);
    return e;
}
inline LinearExpr operator-(LinearExpr a, const LinearExpr& b) {
    for (auto [i, c] : b.terms) a.terms.push_back({i, -c});
    a.constant -= b.constant;
    return a;
}
// The equality a == b as a constraint row.
inline LinearConstraint equal(const LinearExpr& a, const LinearExpr& b, std::string kind) {
    LinearExpr d = a - b;
    return {d.terms, -d.constant, std::move(kind)};
}

inline const char* axis_name(int k) {
    return k == 0 ? "x" : k == 1 ? "y" : k == 2 ? "z" : "length";
}

}  // namespace fab::shelf
