#include "shelf/feasibility.h"

#include <cmath>

#include "shelf/snapping.h"

namespace fab::shelf {
namespace {

LinearExpr face(const Shelf& s, int i, int axis, int side) {
    return face_expr(s.planks[i], i, s.plank, axis, side);
}
LinearExpr constant(double c) {
    return LinearExpr{{}, c};
}
LinearExpr var(int i, int k, double c = 1.0) {
    return LinearExpr{{{var_index(i, k), c}}, 0};
}

}  // namespace

std::vector<Inequality> feasibility_inequalities(const Shelf& s, const FeasibilityParams& p) {
    std::vector<Inequality> out;
    auto add = [&](LinearExpr g, std::string what, bool contact = false) {
        out.push_back({std::move(g), std::move(what), contact});
    };
    for (size_t k = 0; k < s.items.size(); ++k) {
        int pl = s.item_plank[k];
        if (pl < 0) continue;
        for (int ax = 0; ax < 2; ++ax) {
            add(constant(s.items[k].box.min[ax]) - face(s, pl, ax, -1),
                "plank covers item '" + s.items[k].name + "'");
            add(face(s, pl, ax, +1) - constant(s.items[k].box.max[ax]),
                "plank covers item '" + s.items[k].name + "'");
        }
    }
    for (size_t i = 0; i < s.planks.size(); ++i) {
        int pi = int(i);
        double lmin = s.planks[i].horizontal() ? p.min_horizontal : p.min_vertical;
        add(var(pi, 3) - constant(lmin), "plank " + std::to_string(i) + " too short");
        add(constant(s.stock.length) - var(pi, 3),
            "plank " + std::to_string(i) + " longer than stock");
        if (s.has_room) {
            for (int ax = 0; ax < 3; ++ax) {
                add(face(s, pi, ax, -1) - constant(s.room.min[ax]), "plank inside room");
                add(constant(s.room.max[ax]) - face(s, pi, ax, +1), "plank inside room");
            }
        } else {
            add(face(s, pi, 2, -1), "plank above floor");
        }
    }
    for (const Joint& j : s.joints) {
        if (j.kind == JointKind::Stand && j.lower >= 0) {
            for (int ax = 0; ax < 2; ++ax) {
                add(face(s, j.upper, ax, -1) - face(s, j.lower, ax, -1), "vertical stands on plank",
                    true);
                add(face(s, j.lower, ax, +1) - face(s, j.upper, ax, +1), "vertical stands on plank",
                    true);
            }
        } else if (j.kind == JointKind::Rest) {
            int a = s.planks[j.upper].length_axis();
            add(face(s, j.lower, a, -1) - face(s, j.upper, a, -1), "plank rests on vertical", true);
            add(face(s, j.upper, a, +1) - face(s, j.lower, a, +1), "plank rests on vertical", true);
        } else if (j.kind == JointKind::Butt) {
            int b = s.planks[j.upper].width_axis;
            add(face(s, j.upper, b, -1) - face(s, j.lower, b, -1), "butt joint within plank", true);
            add(face(s, j.lower, b, +1) - face(s, j.upper, b, +1), "butt joint within plank", true);
        }
    }
    return out;
}

std::vector<ObstaclePair> obstacle_pairs(const Shelf& s) {
    std::vector<ObstaclePair> out;
    for (size_t i = 0; i < s.planks.size(); ++i) {
        for (size_t k = 0; k < s.items.size(); ++k)
            out.push_back({int(i), ObstacleKind::Item, int(k)});
        for (size_t k = 0; k < s.avoid.size(); ++k)
            out.push_back({int(i), ObstacleKind::Zone, int(k)});
        for (size_t k = i + 1; k < s.planks.size(); ++k)
            out.push_back({int(i), ObstacleKind::Plank, int(k)});
    }
    return out;
}

std::vector<LinearExpr> separations(const Shelf& s, const ObstaclePair& pr) {
    std::vector<LinearExpr> out;
    for (int ax = 0; ax < 3; ++ax) {
        if (pr.kind == ObstacleKind::Plank) {
            out.push_back(face(s, pr.other, ax, -1) - face(s, pr.plank, ax, +1));
            out.push_back(face(s, pr.plank, ax, -1) - face(s, pr.other, ax, +1));
        } else {
            const Box& o =
                pr.kind == ObstacleKind::Item ? s.items[pr.other].box : s.avoid[pr.other].box;
            out.push_back(constant(o.min[ax]) - face(s, pr.plank, ax, +1));
            out.push_back(face(s, pr.plank, ax, -1) - constant(o.max[ax]));
        }
    }
    return out;
}

std::vector<ObstaclePair> collisions(const Shelf& s) {
    std::vector<ObstaclePair> out;
    std::vector<Box> boxes;
    for (const Plank& p : s.planks) boxes.push_back(plank_box(p, s.plank));
    for (size_t i = 0; i < boxes.size(); ++i) {
        for (size_t k = 0; k < s.items.size(); ++k)
            if (overlaps(boxes[i], s.items[k].box))
                out.push_back({int(i), ObstacleKind::Item, int(k)});
        for (size_t k = 0; k < s.avoid.size(); ++k)
            if (overlaps(boxes[i], s.avoid[k].box))
                out.push_back({int(i), ObstacleKind::Zone, int(k)});
        for (size_t k = i + 1; k < boxes.size(); ++k)
            if (overlaps(boxes[i], boxes[k])) out.push_back({int(i), ObstacleKind::Plank, int(k)});
    }
    return out;
}

int supported_items(const Shelf& s, double tol) {
    int n = 0;
    for (size_t k = 0; k < s.items.size(); ++k) {
        int pl = k < s.item_plank.size() ? s.item_plank[k] : -1;
        if (pl < 0 || pl >= int(s.planks.size()) || !s.planks[pl].horizontal()) continue;
        Box b = plank_box(s.planks[pl], s.plank);
        const Box& it = s.items[k].box;
        if (std::abs(b.max.z - it.min.z) <= tol && b.min.x <= it.min.x + tol &&
            b.max.x >= it.max.x - tol && b.min.y <= it.min.y + tol && b.max.y >= it.max.y - tol)
            ++n;
    }
    return n;
}

bool connected(const Shelf& s, const FeasibilityParams& p) {
    std::vector<double> u = state_vector(s);
    double tol = std::max(p.tolerance, 1e-4);
    for (const LinearConstraint& c : s.constraints) {
        double v = -c.rhs;
        for (auto [i, k] : c.terms) v += k * u[i];
        if (std::abs(v) > tol) return false;
    }
    for (const Inequality& q : feasibility_inequalities(s, p))
        if (q.contact && q.g.eval(u) < -tol) return false;
    return true;
}

Assessment assess(const Shelf& s, const FeasibilityParams& p) {
    Assessment a;
    std::vector<double> u = state_vector(s);
    a.collisions = int(collisions(s).size());
    a.supported = supported_items(s);
    a.connected = connected(s, p);
    a.ends_held = free_edges(s).empty();
    StabilityReport st = check_stability(s, p.stability);
    a.stable = st.stable;
    a.margin = st.margin;
    bool ineq = true;
    for (const Inequality& q : feasibility_inequalities(s, p))
        if (q.g.eval(u) < -std::max(p.tolerance, 1e-4)) {
            ineq = false;
            if (a.first_problem.empty()) a.first_problem = q.what;
        }
    if (a.collisions && a.first_problem.empty()) a.first_problem = "collision";
    if (!a.stable && a.first_problem.empty()) a.first_problem = "unstable";
    a.feasible = ineq && a.collisions == 0 && a.supported == int(s.items.size()) && a.connected &&
                 a.ends_held && a.stable;
    return a;
}

}  // namespace fab::shelf
