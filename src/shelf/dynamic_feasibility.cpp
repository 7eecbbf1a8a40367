#include "shelf/dynamic_feasibility.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "shelf/linear_constraints.h"

namespace fab::shelf {
namespace {

struct Violation {
    int inequality = -1;  // index into the inequality list, or
    ObstaclePair pair;    // an overlapping pair (when inequality < 0 and !unstable)
    bool unstable = false;
};

// Evaluates the feasibility conditions at any U(S) of one shelf.
class Checker {
  public:
    Checker(const Shelf& s, const FeasibilityParams& p)
        : shelf_(s), params_(p), inequalities_(feasibility_inequalities(s, p)) {}

    bool ok(const std::vector<double>& u, std::vector<Violation>* out = nullptr) {
        bool good = true;
        double tol = params_.tolerance;
        for (size_t i = 0; i < inequalities_.size(); ++i)
            if (inequalities_[i].g.eval(u) < -tol) {
                good = false;
                if (!out) return false;
                out->push_back({int(i), {}, false});
            }
        set_state(shelf_, u);
        for (const ObstaclePair& pr : collisions(shelf_)) {
            good = false;
            if (!out) return false;
            out->push_back({-1, pr, false});
        }
        if (!check_stability(shelf_, params_.stability).stable) {
            good = false;
            if (out) out->push_back({-1, {}, true});
        }
        return good;
    }
    const Inequality& inequality(int i) const { return inequalities_[size_t(i)]; }
    const Shelf& shelf() const { return shelf_; }

  private:
    Shelf shelf_;
    FeasibilityParams params_;
    std::vector<Inequality> inequalities_;
};

std::vector<double> along(const std::vector<double>& base, const std::vector<double>& d, double a) {
    std::vector<double> u(base.size());
    for (size_t i = 0; i < u.size(); ++i) u[i] = base[i] + a * d[i];
    return u;
}

LinearConstraint freeze(const LinearExpr& g, double value, std::string kind) {
    return {g.terms, value - g.constant, std::move(kind)};
}

}  // namespace

DynamicResult dynamic_feasibility(const Shelf& s, const std::vector<LinearConstraint>& edit_rows,
                                  const DynamicParams& p) {
    DynamicResult res;
    Checker check(s, p.feasibility);
    std::vector<double> base = state_vector(s);
    res.u = base;
    res.start_feasible = check.ok(base);
    if (!res.start_feasible) return res;
    double step = std::min(p.sample_mm, s.plank.thickness / 2);
    for (const Item& it : s.items)
        for (int k = 0; k < 3; ++k) step = std::min(step, it.box.size()[k] / 2);
    for (const Zone& z : s.avoid)
        for (int k = 0; k < 3; ++k) step = std::min(step, z.box.size()[k] / 2);
    step = std::max(step, 0.05);
    std::vector<LinearConstraint> dynamic;
    std::set<std::tuple<int, int, int, int>> added;  // (inequality | pair kind, plank, other, face)
    for (res.rounds = 0; res.rounds < p.max_rounds; ++res.rounds) {
        // Line 1/8: U(S) <- Solve(C, U(S) + u). The least-norm change is linear in the edit, so
        // Solve(C, U(S) + m u) = U(S) + m (U1 - U(S)) and one solve serves the whole bisection.
        std::vector<LinearConstraint> rows = s.constraints;
        rows.insert(rows.end(), dynamic.begin(), dynamic.end());
        rows.insert(rows.end(), edit_rows.begin(), edit_rows.end());
        LeastNormResult sol = solve_least_norm(rows, base);
        ++res.solves;
        if (!sol.consistent) return res;  // the edit cannot go further: best found so far
        if (check.ok(sol.u)) {
            res.u = sol.u;
            res.reached = true;
            return res;
        }
        std::vector<double> d(base.size());
        double maxd = 0;
        for (size_t i = 0; i < d.size(); ++i)
            maxd = std::max(maxd, std::abs(d[i] = sol.u[i] - base[i]));
        // Search the first violation: coarse scan, then bisection on alpha (lines 4-12).
        double l = 0, r = 1;
        int steps = std::max(1, int(std::ceil(maxd / step)));
        for (int i = 1; i <= steps; ++i) {
            double a = double(i) / steps;
            if (!check.ok(along(base, d, a))) {
                r = a;
                break;
            }
            l = a;
        }
        while ((r - l) * maxd > p.epsilon_mm) {
            double m = (l + r) / 2;
            (check.ok(along(base, d, m)) ? l : r) = m;
        }
        std::vector<double> ul = along(base, d, l), ur = along(base, d, r);
        res.u = ul;
        // Line 13: AddDynamicConstraints, from the states just before and just after.
        std::vector<Violation> viol;
        check.ok(ur, &viol);
        size_t before = dynamic.size();
        for (const Violation& v : viol) {
            if (v.unstable) continue;  // no equality can restore stability: stop here
            if (v.inequality >= 0) {
                if (!added.insert({-1, v.inequality, 0, 0}).second) continue;
                const LinearExpr& g = check.inequality(v.inequality).g;
                dynamic.push_back(
                    freeze(g, g.eval(ul), "dynamic: " + check.inequality(v.inequality).what));
                continue;
            }
            std::vector<LinearExpr> seps = separations(check.shelf(), v.pair);
            int face = 0;
            for (int k = 1; k < 6; ++k)
                if (seps[k].eval(ul) > seps[face].eval(ul)) face = k;
            if (!added.insert({int(v.pair.kind), v.pair.plank, v.pair.other, face}).second)
                continue;
            dynamic.push_back(freeze(seps[face], seps[face].eval(ul), "dynamic: keep clear"));
        }
        res.dynamic_constraints = int(dynamic.size());
        if (dynamic.size() == before) return res;  // lines 14-15: nothing to add
        base = ul;                                 // line 17: recurse from alpha = l
    }
    return res;
}

}  // namespace fab::shelf
