// The SIMP loop of top88 (Andreassen et al. 2011, lines 33-85) for several load cases and an
// optional volume schedule: analysis, sensitivities, filtering, OC update, until the largest
// density change is at most tol or max_iter iterations.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/progress.h"
#include "topopt/fem_assembly.h"
#include "topopt/filters.h"
#include "topopt/oc_update.h"
#include "topopt/topopt.h"

namespace fab::topopt {

namespace {

// Per-element strain energy u_e' KE u_e of every load case, summed, and per-case compliances.
void element_energies(const Problem& p, const ElementMatrix& ke,
                      const std::vector<std::vector<double>>& u, const std::vector<double>& modulus,
                      std::vector<double>& ce_sum, std::vector<double>& case_compliance) {
    const int ne = p.elements(), nt = int(u.size());
    ce_sum.assign(ne, 0.0);
    case_compliance.assign(nt, 0.0);
    for (int e = 0; e < ne; ++e) {
        auto dofs = element_dofs(p, e);
        for (int t = 0; t < nt; ++t) {
            double ue[8];
            for (int a = 0; a < 8; ++a) ue[a] = u[t][dofs[a]];
            double ce = 0;
            for (int a = 0; a < 8; ++a) {
                double row = 0;
                for (int b = 0; b < 8; ++b) row += ke[a * 8 + b] * ue[b];
                ce += ue[a] * row;
            }
            ce *= p.thickness;
            ce_sum[e] += ce;
            case_compliance[t] += modulus[e] * ce;
        }
    }
}

std::vector<double> passive_values(const Problem& p) {
    std::vector<double> fixed;
    if (p.passive.empty()) return fixed;
    fixed.assign(p.elements(), -1.0);
    for (int e = 0; e < p.elements(); ++e)
        if (p.passive[e] == Passive::Void)
            fixed[e] = 0.0;
        else if (p.passive[e] == Passive::Solid)
            fixed[e] = 1.0;
    return fixed;
}

void apply_passive(const std::vector<double>& fixed, std::vector<double>& x) {
    for (size_t e = 0; e < fixed.size(); ++e)
        if (fixed[e] >= 0) x[e] = fixed[e];
}

VolumeMap volume_map(const Problem& p, const FilterMatrix& H, const std::vector<double>& fixed) {
    VolumeMap v;
    const int ne = p.elements();
    if (p.filter != Filter::Density) {
        v.weights.assign(ne, 1.0);
        return v;
    }
    // sum_i xPhys_i = sum_{i free} (H x)_i / Hs_i + #solid = sum_j x_j sum_{i free} H_ij / Hs_i +
    // #solid
    v.weights.assign(ne, 0.0);
    for (int i = 0; i < ne; ++i) {
        if (!fixed.empty() && fixed[i] >= 0) {
            v.offset += fixed[i];
            continue;
        }
        for (int k = H.rowptr[i]; k < H.rowptr[i + 1]; ++k)
            v.weights[H.cols[k]] += H.weights[k] / H.hs[i];
    }
    return v;
}

// The optimal design does not depend on the scale of the loads, but the sensitivities do (as
// |f|^2): loads of 1e-200 or 1e+200 under- or overflow them. Loads whose largest entry lies
// outside [2^-64, 2^64] are scaled by a power of two (exact) to about 1 and the compliances
// scaled back; others are left as they are (equivalent load sets, such as the reduced cases of
// load_reduction.h, then see the same sensitivities).
double load_scale(const Problem& p) {
    double fmax = 0;
    for (const auto& f : p.loads)
        for (double v : f) fmax = std::max(fmax, std::abs(v));
    if (!(fmax > 0) || !std::isfinite(fmax)) return 1.0;
    if (fmax >= 0x1p-64 && fmax <= 0x1p64) return 1.0;
    return std::ldexp(1.0, std::ilogb(fmax));
}

Problem with_scaled_loads(const Problem& p, double scale) {
    Problem q = p;
    for (auto& f : q.loads)
        for (double& v : f) v /= scale;
    return q;
}

void rescale_compliances(Result& r, double scale) {
    const double s2 = scale * scale;
    for (double& c : r.compliance_history) c *= s2;
    for (double& c : r.case_compliance) c *= s2;
    for (Stage& st : r.stages) st.compliance *= s2;
    r.compliance *= s2;
    if (!std::isfinite(r.compliance)) {
        char what[120];
        std::snprintf(
            what, sizeof what,
            "the loads are too large: the compliance overflows (largest nodal force ~%.3g)", scale);
        throw InputError("", what);
    }
}

Result optimize_unit(const Problem& p, const Options& options, const ProgressCallback& progress,
                     double scale);

}  // namespace

Result optimize(const Problem& p, const Options& options, const ProgressCallback& progress) {
    validate(p);
    const double scale = load_scale(p);
    if (scale == 1.0) return optimize_unit(p, options, progress, 1.0);
    return optimize_unit(with_scaled_loads(p, scale), options, progress, scale);
}

namespace {

Result optimize_unit(const Problem& p, const Options& options, const ProgressCallback& progress,
                     double scale) {
    Stopwatch total;
    Result result;
    const int ne = p.elements();
    FemSolver fem(p, options.solver);
    const FilterMatrix H =
        p.filter == Filter::None ? FilterMatrix{} : build_filter(p.nelx, p.nely, p.rmin);
    const std::vector<double> fixed = passive_values(p);
    const VolumeMap volume = volume_map(p, H, fixed);
    result.setup_seconds = total.seconds();

    const std::vector<double> targets =
        p.volfrac_schedule.empty() ? std::vector<double>{p.volfrac} : p.volfrac_schedule;
    std::vector<double> x(ne, targets.front()), xphys, x_new, modulus(ne), dc(ne), dv(ne), ce;
    apply_passive(fixed, x);
    xphys = x;  // top88 line 30: xPhys = x (no filtering of the initial design)
    std::vector<std::vector<double>> u;
    bool stopped = false;
    for (size_t s = 0; s < targets.size() && !stopped; ++s) {
        Stage stage;
        stage.volfrac = targets[s];
        bool converged = false;
        for (int it = 0; it < p.max_iter; ++it) {
            for (int e = 0; e < ne; ++e)
                modulus[e] = p.Emin + std::pow(xphys[e], p.penal) * (p.E0 - p.Emin);
            fem.solve(modulus, u);
            element_energies(p, fem.ke(), u, modulus, ce, result.case_compliance);
            double c = 0;
            for (double v : result.case_compliance) c += v;
            for (int e = 0; e < ne; ++e) {
                dc[e] = -p.penal * (p.E0 - p.Emin) * std::pow(xphys[e], p.penal - 1) * ce[e];
                dv[e] = 1.0;
            }
            if (p.filter == Filter::Sensitivity) {
                filter_sensitivities(H, x, dc);
            } else if (p.filter == Filter::Density) {
                filter_gradient(H, dc);
                filter_gradient(H, dv);
            }
            double change = oc_update(x, dc, dv, volume, targets[s] * ne, fixed, x_new);
            x.swap(x_new);
            if (p.filter == Filter::Density) {
                filter_densities(H, x, xphys);
                apply_passive(fixed, xphys);
            } else {
                xphys = x;
            }
            double mean = 0;
            for (double v : xphys) mean += v;
            mean /= ne;
            result.compliance_history.push_back(c);
            result.change_history.push_back(change);
            ++result.iterations;
            stage.iterations = it + 1;
            stage.compliance = c;
            if (progress &&
                !progress({result.iterations, c * scale * scale, mean, change, int(s), &xphys})) {
                stopped = true;
                break;
            }
            if (change <= p.tol) {
                converged = true;
                break;
            }
        }
        stage.densities = xphys;
        result.stages.push_back(std::move(stage));
        result.converged = converged;
    }
    result.densities = xphys;
    result.compliance = result.compliance_history.empty() ? 0.0 : result.compliance_history.back();
    double mean = 0;
    for (double v : xphys) mean += v;
    result.volume_fraction = mean / ne;
    result.seconds = total.seconds();
    rescale_compliances(result, scale);
    return result;
}

}  // namespace

std::vector<double> evaluate_compliance(const Problem& p, const std::vector<double>& densities,
                                        const Options& options) {
    validate(p);
    if (int(densities.size()) != p.elements())
        throw InputError("", "density field has " + std::to_string(densities.size()) +
                                 " entries, the grid has " + std::to_string(p.elements()));
    const double scale = load_scale(p);
    const Problem unit = with_scaled_loads(p, scale);  // FemSolver keeps a reference
    FemSolver fem(unit, options.solver);
    std::vector<double> modulus(p.elements()), ce, cases;
    for (int e = 0; e < p.elements(); ++e)
        modulus[e] = p.Emin + std::pow(densities[e], p.penal) * (p.E0 - p.Emin);
    std::vector<std::vector<double>> u;
    fem.solve(modulus, u);
    element_energies(p, fem.ke(), u, modulus, ce, cases);
    for (double& c : cases) c *= scale * scale;
    return cases;
}

}  // namespace fab::topopt
