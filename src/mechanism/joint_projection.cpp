// Each step linearises the joint constraints C(q) = 0 (q: centre and angle of every moving body)
// and takes the mass-weighted least correction, dq = W Jᵀ λ with (J W Jᵀ + εI) λ = −C. A scissor
// chain's loops make J W Jᵀ singular (its hinges are redundant); ε keeps the system solvable and
// only perturbs λ along the redundant directions, which Jᵀ maps to no motion.
#include "mechanism/joint_projection.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <optional>

namespace fab::mechanism {

namespace {

Vec2 anchor(const ProjectedBody& b, Vec2 r) {
    return b.centre + rotate(r, b.angle);
}

struct Residual {
    Eigen::VectorXd c;  // two rows per joint (anchor of a − anchor of b), one more per weld
    double worst_distance = 0, worst_angle = 0;
};

Residual residual(const std::vector<ProjectedBody>& bodies,
                  const std::vector<ProjectedJoint>& joints, const std::vector<int>& row) {
    Residual r;
    r.c.resize(row.back());
    for (size_t k = 0; k < joints.size(); ++k) {
        const ProjectedJoint& j = joints[k];
        const Vec2 d = anchor(bodies[j.a], j.ra) - anchor(bodies[j.b], j.rb);
        r.c[row[k]] = d.x, r.c[row[k] + 1] = d.y;
        r.worst_distance = std::max(r.worst_distance, norm(d));
        if (!j.weld) continue;
        const double e = bodies[j.b].angle - bodies[j.a].angle - j.reference_angle;
        r.c[row[k] + 2] = e;
        r.worst_angle = std::max(r.worst_angle, std::abs(e));
    }
    return r;
}

using Triplets = std::vector<Eigen::Triplet<double>>;

// ∂C/∂q: a body's centre moves its anchor as itself, its angle by perp(R r) per radian.
Triplets jacobian(const std::vector<ProjectedBody>& bodies,
                  const std::vector<ProjectedJoint>& joints, const std::vector<int>& row,
                  const std::vector<int>& var) {
    Triplets t;
    for (size_t k = 0; k < joints.size(); ++k) {
        const ProjectedJoint& j = joints[k];
        const int r = row[k];
        auto body = [&](int b, Vec2 local, double sign) {
            if (var[b] < 0) return;
            const Vec2 arm = perp(rotate(local, bodies[b].angle));
            t.emplace_back(r, var[b], sign);
            t.emplace_back(r + 1, var[b] + 1, sign);
            t.emplace_back(r, var[b] + 2, sign * arm.x);
            t.emplace_back(r + 1, var[b] + 2, sign * arm.y);
            if (j.weld) t.emplace_back(r + 2, var[b] + 2, -sign);
        };
        body(j.a, j.ra, 1.0);
        body(j.b, j.rb, -1.0);
    }
    return t;
}

}  // namespace

double joint_error(const std::vector<ProjectedBody>& bodies,
                   const std::vector<ProjectedJoint>& joints) {
    double worst = 0;
    for (const ProjectedJoint& j : joints)
        worst = std::max(worst, distance(anchor(bodies[j.a], j.ra), anchor(bodies[j.b], j.rb)));
    return worst;
}

int project_joints(std::vector<ProjectedBody>& bodies, const std::vector<ProjectedJoint>& all,
                   double tolerance, int max_iterations) {
    std::vector<int> var(bodies.size(), -1), row{0};
    int vars = 0;
    for (size_t b = 0; b < bodies.size(); ++b)
        if (bodies[b].inv_mass > 0 || bodies[b].inv_inertia > 0) var[b] = vars, vars += 3;
    std::vector<ProjectedJoint> joints;  // those that something can move
    for (const ProjectedJoint& j : all)
        if (var[j.a] >= 0 || var[j.b] >= 0) joints.push_back(j);
    for (const ProjectedJoint& j : joints) row.push_back(row.back() + (j.weld ? 3 : 2));
    if (vars == 0 || joints.empty()) return 0;
    Eigen::VectorXd w(vars);
    for (size_t b = 0; b < bodies.size(); ++b)
        if (var[b] >= 0)
            w.segment<3>(var[b]) << bodies[b].inv_mass, bodies[b].inv_mass, bodies[b].inv_inertia;
    auto solve = [&](const Eigen::VectorXd& rhs) -> std::optional<Eigen::VectorXd> {
        // The least W-weighted dq with J dq = rhs, J at the current positions.
        const Triplets t = jacobian(bodies, joints, row, var);
        Eigen::SparseMatrix<double> J(row.back(), vars);
        J.setFromTriplets(t.begin(), t.end());
        const Eigen::SparseMatrix<double> JW = J * w.asDiagonal();
        Eigen::SparseMatrix<double> A = JW * J.transpose();
        double scale = 0;
        for (int k = 0; k < A.rows(); ++k) scale = std::max(scale, A.coeff(k, k));
        for (int k = 0; k < A.rows(); ++k) A.coeffRef(k, k) += 1e-10 * scale;
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
        if (solver.info() != Eigen::Success) return std::nullopt;
        return Eigen::VectorXd(JW.transpose() * solver.solve(rhs));
    };
    auto moving = [&](auto&& f) {
        for (size_t b = 0; b < bodies.size(); ++b)
            if (var[b] >= 0) f(bodies[b], var[b]);
    };
    int it = 0;
    for (; it < max_iterations; ++it) {
        const Residual r = residual(bodies, joints, row);
        if (r.worst_distance <= tolerance && r.worst_angle <= 1e-9) break;
        const auto dq = solve(-r.c);
        if (!dq) return it;
        moving([&](ProjectedBody& b, int v) {
            b.centre += Vec2{(*dq)[v], (*dq)[v + 1]};
            b.angle += (*dq)[v + 2];
        });
    }
    Eigen::VectorXd q(vars);
    moving([&](ProjectedBody& b, int v) { q.segment<3>(v) << b.velocity.x, b.velocity.y, b.spin; });
    const Triplets t = jacobian(bodies, joints, row, var);
    Eigen::SparseMatrix<double> J(row.back(), vars);
    J.setFromTriplets(t.begin(), t.end());
    Eigen::VectorXd rhs = -(J * q);
    for (size_t k = 0; k < joints.size(); ++k)
        if (joints[k].driven) rhs[row[k] + 2] = 0;
    if (const auto dv = solve(rhs))
        moving([&](ProjectedBody& b, int v) {
            b.velocity += Vec2{(*dv)[v], (*dv)[v + 1]};
            b.spin += (*dv)[v + 2];
        });
    return it;
}

}  // namespace fab::mechanism
