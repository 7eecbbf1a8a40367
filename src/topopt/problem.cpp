// Problem checks, the top88 MBB preset, and builders from millimetre geometry.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "core/error.h"
#include "topopt/topopt.h"

namespace fab::topopt {

namespace {

constexpr long kMaxElements = 1'000'000;   // the factor of K then needs ~2 GB
constexpr double kMaxFilterEntries = 1e8;  // weights stored by the filter matrix

void require(bool ok, const std::string& what) {
    if (!ok) throw InputError("", what);
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// The fixed dofs must remove the three rigid-body motions of the plane (two translations and a
// rotation): the 3-column matrix of those motions restricted to the fixed dofs needs rank 3.
void check_rigid_body_modes(const Problem& p) {
    double G[3][3] = {};
    const double cx = p.nelx / 2.0, cy = p.nely / 2.0, s = 1.0 / std::max(p.nelx, p.nely);
    std::set<int> fixed(p.fixed_dofs.begin(), p.fixed_dofs.end());
    bool any_x = false, any_y = false;
    for (int d : fixed) {
        int n = d / 2, i = n % (p.nelx + 1), j = n / (p.nelx + 1);
        double r[3];
        if (d % 2 == 0) {
            r[0] = 1, r[1] = 0, r[2] = -(j - cy) * s;
            any_x = true;
        } else {
            r[0] = 0, r[1] = 1, r[2] = (i - cx) * s;
            any_y = true;
        }
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) G[a][b] += r[a] * r[b];
    }
    require(any_x, "no support holds the structure horizontally (fix some x degrees of freedom)");
    require(any_y, "no support holds the structure vertically (fix some y degrees of freedom)");
    double det = G[0][0] * (G[1][1] * G[2][2] - G[1][2] * G[2][1]) -
                 G[0][1] * (G[1][0] * G[2][2] - G[1][2] * G[2][0]) +
                 G[0][2] * (G[1][0] * G[2][1] - G[1][1] * G[2][0]);
    double scale = G[0][0] * G[1][1] * G[2][2];
    require(scale > 0 && det > 1e-9 * scale,
            "the supports leave the structure free to rotate (the stiffness matrix is singular): "
            "fix degrees of freedom at two different places");
}

}  // namespace

void validate(const Problem& p) {
    require(p.nelx >= 1 && p.nely >= 1, "the grid needs at least 1x1 elements, got " +
                                            std::to_string(p.nelx) + "x" + std::to_string(p.nely));
    require(long(p.nelx) * p.nely <= kMaxElements,
            "the grid is too large (" + std::to_string(long(p.nelx) * p.nely) +
                " elements, at most " + std::to_string(kMaxElements) + ")");
    require(std::isfinite(p.h) && p.h > 0, "element size must be positive, got " + num(p.h));
    require(std::isfinite(p.origin.x) && std::isfinite(p.origin.y), "domain origin is not finite");
    require(std::isfinite(p.E0) && p.E0 > 0,
            "Young's modulus E0 must be positive, got " + num(p.E0));
    require(std::isfinite(p.Emin) && p.Emin >= 0 && p.Emin < p.E0,
            "Emin must be in [0, E0), got " + num(p.Emin));
    require(std::isfinite(p.nu) && p.nu > -1 && p.nu < 0.5,
            "Poisson's ratio must be in (-1, 0.5), got " + num(p.nu));
    require(std::isfinite(p.thickness) && p.thickness > 0,
            "thickness must be positive, got " + num(p.thickness));
    require(std::isfinite(p.penal) && p.penal >= 1 && p.penal <= 10,
            "penalty must be in [1, 10], got " + num(p.penal));
    require(p.filter == Filter::None || (std::isfinite(p.rmin) && p.rmin > 0 && p.rmin <= 100),
            "filter radius rmin must be in (0, 100] elements, got " + num(p.rmin));
    if (p.filter != Filter::None) {
        double side = 2.0 * std::max(0.0, std::ceil(p.rmin) - 1) + 1;
        require(side * side * double(p.elements()) <= kMaxFilterEntries,
                "filter radius " + num(p.rmin) + " is too large for a " + std::to_string(p.nelx) +
                    "x" + std::to_string(p.nely) +
                    " grid (the filter would hold over 1e8 weights)");
    }
    require(std::isfinite(p.tol) && p.tol > 0, "tol must be positive, got " + num(p.tol));
    require(p.max_iter >= 1 && p.max_iter <= 100000,
            "max_iter must be in [1, 100000], got " + std::to_string(p.max_iter));
    std::vector<double> targets =
        p.volfrac_schedule.empty() ? std::vector<double>{p.volfrac} : p.volfrac_schedule;
    for (double v : targets)
        require(std::isfinite(v) && v > 0 && v <= 1,
                "volume fraction must be in (0, 1], got " + num(v));
    require(p.passive.empty() || int(p.passive.size()) == p.elements(),
            "passive mask has " + std::to_string(p.passive.size()) + " entries, the grid has " +
                std::to_string(p.elements()) + " elements");
    long solid = std::count(p.passive.begin(), p.passive.end(), Passive::Solid);
    long voids = std::count(p.passive.begin(), p.passive.end(), Passive::Void);
    require(solid + voids < p.elements(), "every element is passive: nothing to optimise");
    for (double v : targets)
        require(solid <= v * p.elements() + 1e-9,
                "the passive solid regions alone (" + num(double(solid) / p.elements()) +
                    " of the domain) exceed the volume fraction " + num(v));

    require(!p.fixed_dofs.empty(),
            "no supports: the structure is free to move (fix some degrees of freedom)");
    std::vector<char> fixed(p.dofs(), 0);
    for (int d : p.fixed_dofs) {
        require(d >= 0 && d < p.dofs(), "fixed degree of freedom " + std::to_string(d) +
                                            " is outside the grid (0.." +
                                            std::to_string(p.dofs() - 1) + ")");
        fixed[d] = 1;
    }
    require(std::count(fixed.begin(), fixed.end(), 0) > 0, "every degree of freedom is fixed");
    check_rigid_body_modes(p);

    require(!p.loads.empty(), "no loads: give at least one load case");
    for (size_t t = 0; t < p.loads.size(); ++t) {
        const auto& f = p.loads[t];
        require(int(f.size()) == p.dofs(),
                "load case " + std::to_string(t + 1) + " has " + std::to_string(f.size()) +
                    " entries, the grid has " + std::to_string(p.dofs()) + " dofs");
        bool any = false;
        for (int d = 0; d < p.dofs(); ++d) {
            require(std::isfinite(f[d]),
                    "load case " + std::to_string(t + 1) + " has a non-finite force");
            if (f[d] != 0 && !fixed[d]) any = true;
        }
        require(any,
                "load case " + std::to_string(t + 1) + " has no force on a free degree of freedom");
    }
}

Problem mbb_problem(int nelx, int nely, double volfrac, double penal, double rmin, Filter filter) {
    Problem p;
    p.nelx = nelx;
    p.nely = nely;
    p.volfrac = volfrac;
    p.penal = penal;
    p.rmin = rmin;
    p.filter = filter;
    if (nelx < 1 || nely < 1) return p;  // validate() reports it
    // top88 lines 26-28: F(2,1) = -1; fixeddofs = union(1:2:2(nely+1), 2(nelx+1)(nely+1)).
    p.loads.assign(1, std::vector<double>(p.dofs(), 0.0));
    p.loads[0][2 * p.node(0, nely) + 1] = -1.0;
    for (int j = 0; j <= nely; ++j) p.fixed_dofs.push_back(2 * p.node(0, j));
    p.fixed_dofs.push_back(2 * p.node(nelx, 0) + 1);
    return p;
}

Problem chassis_problem(Vec2 origin, Vec2 size, double element_mm) {
    Problem p;
    p.h = element_mm;
    p.origin = origin;
    p.nelx = std::max(1, int(std::ceil(size.x / element_mm - 1e-9)));
    p.nely = std::max(1, int(std::ceil(size.y / element_mm - 1e-9)));
    p.E0 = 2300.0;
    p.Emin = 1e-9 * p.E0;
    p.nu = 0.35;
    p.penal = 3.0;
    p.filter = Filter::Density;
    p.rmin = 1.5;
    p.volfrac = 0.10;
    return p;
}

std::pair<int, int> nearest_node(const Problem& p, Vec2 q) {
    int i = int(std::lround((q.x - p.origin.x) / p.h)),
        j = int(std::lround((q.y - p.origin.y) / p.h));
    return {std::clamp(i, 0, p.nelx), std::clamp(j, 0, p.nely)};
}

bool inside_domain(const Problem& p, Vec2 q, double slack) {
    return q.x >= p.origin.x - slack && q.y >= p.origin.y - slack &&
           q.x <= p.origin.x + p.nelx * p.h + slack && q.y <= p.origin.y + p.nely * p.h + slack;
}

std::vector<int> nodes_in_region(const Problem& p, const Paths& region) {
    std::vector<int> nodes;
    Bounds2 b = bounds(region);
    if (b.empty()) return nodes;
    auto [i0, j0] = nearest_node(p, b.min);
    auto [i1, j1] = nearest_node(p, b.max);
    for (int j = std::max(0, j0 - 1); j <= std::min(p.nely, j1 + 1); ++j)
        for (int i = std::max(0, i0 - 1); i <= std::min(p.nelx, i1 + 1); ++i) {
            Vec2 q = p.node_position(i, j);
            bool in = point_in_paths(q, region);
            for (const Path& ring : region) in = in || point_in_polygon(q, ring) == -1;
            if (in) nodes.push_back(p.node(i, j));
        }
    return nodes;
}

std::vector<int> nodes_near_segment(const Problem& p, Vec2 a, Vec2 b, double radius) {
    std::vector<int> nodes;
    for (int j = 0; j <= p.nely; ++j)
        for (int i = 0; i <= p.nelx; ++i) {
            Vec2 q = p.node_position(i, j), ab = b - a;
            double len2 = dot(ab, ab);
            double t = len2 > 0 ? std::clamp(dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
            if (distance(q, a + ab * t) <= radius + 1e-9) nodes.push_back(p.node(i, j));
        }
    return nodes;
}

void fix_nodes(Problem& p, const std::vector<int>& nodes, bool fix_x, bool fix_y) {
    for (int n : nodes) {
        if (fix_x) p.fixed_dofs.push_back(2 * n);
        if (fix_y) p.fixed_dofs.push_back(2 * n + 1);
    }
}

void add_force(Problem& p, int load_case, const std::vector<int>& nodes, Vec2 f) {
    if (load_case < 0) return;
    while (int(p.loads.size()) <= load_case) p.loads.emplace_back(p.dofs(), 0.0);
    if (nodes.empty()) return;
    for (int n : nodes) {
        p.loads[load_case][2 * n] += f.x / double(nodes.size());
        p.loads[load_case][2 * n + 1] += f.y / double(nodes.size());
    }
}

void set_passive(Problem& p, const Paths& region, Passive state) {
    if (p.passive.empty()) p.passive.assign(p.elements(), Passive::Free);
    for (int j = 0; j < p.nely; ++j)
        for (int i = 0; i < p.nelx; ++i) {
            Vec2 c{p.origin.x + (i + 0.5) * p.h, p.origin.y + (j + 0.5) * p.h};
            if (point_in_paths(c, region)) p.passive[p.element(i, j)] = state;
        }
}

std::vector<Vec2> support_and_load_points(const Problem& p) {
    std::set<int> nodes;
    for (int d : p.fixed_dofs) nodes.insert(d / 2);
    for (const auto& f : p.loads)
        for (int d = 0; d < int(f.size()); ++d)
            if (f[d] != 0) nodes.insert(d / 2);
    std::vector<Vec2> pts;
    for (int n : nodes) pts.push_back(p.node_position(n % (p.nelx + 1), n / (p.nelx + 1)));
    return pts;
}

}  // namespace fab::topopt
