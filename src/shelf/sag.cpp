#include "shelf/sag.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/error.h"
#include "shelf/snapping.h"

namespace fab::shelf {
namespace {

constexpr double kG = 9.81;    // N per kg
constexpr int kPieces = 64;    // point loads per distributed load (midpoint rule)
constexpr int kSamples = 201;  // points along a span where the deflection is evaluated

struct Load {
    double x = 0, newtons = 0;
};

struct Beam {
    double lo = 0, hi = 0;
    std::vector<double> supports;  // sorted, along the plank's length axis
    std::vector<Load> loads;
};

void spread(std::vector<Load>& out, double a, double b, double newtons) {
    if (b <= a || newtons <= 0) return;
    for (int k = 0; k < kPieces; ++k)
        out.push_back({a + (b - a) * (k + 0.5) / kPieces, newtons / kPieces});
}

// Deflection at x of a simply supported span [0, L] under point load F at a (Euler-Bernoulli).
double point_deflection(double L, double a, double F, double x, double EI) {
    if (x > a) return point_deflection(L, L - a, F, L - x, EI);
    double b = L - a;
    return F * b * x * (L * L - b * b - x * x) / (6 * EI * L);
}

// Spans and cantilevers of one beam with their loads, deflections and support reactions.
std::vector<SpanSag> solve_beam(const Beam& bm, int plank, double EI, double ratio, double T,
                                std::vector<double>& reactions) {
    const std::vector<double>& s = bm.supports;
    const size_t k = s.size();
    reactions.assign(k, 0.0);
    std::vector<SpanSag> out;
    if (k == 0) return out;
    std::vector<std::vector<Load>> in_span(k + 1);  // 0: left cantilever, k: right cantilever
    for (const Load& l : bm.loads) {
        size_t i = size_t(std::upper_bound(s.begin(), s.end(), l.x) - s.begin());
        in_span[i].push_back(l);
        if (i == 0)
            reactions[0] += l.newtons;
        else if (i == k)
            reactions[k - 1] += l.newtons;
        else {
            double L = s[i] - s[i - 1];
            reactions[i - 1] += l.newtons * (s[i] - l.x) / L;
            reactions[i] += l.newtons * (l.x - s[i - 1]) / L;
        }
    }
    auto total = [](const std::vector<Load>& v) {
        double n = 0;
        for (const Load& l : v) n += l.newtons;
        return n / kG;
    };
    auto cantilever = [&](double support, double tip, const std::vector<Load>& v) {
        double c = std::abs(tip - support), d = 0;
        for (const Load& l : v) {
            double x = std::abs(l.x - support);
            d += l.newtons * x * x * (3 * c - x) / (6 * EI);
        }
        SpanSag sp{plank, std::min(support, tip), std::max(support, tip), true, total(v),
                   d,     2 * c / ratio};
        if (c > 0.5 * T + 1e-9) {
            out.push_back(sp);
            return 0.0;
        }
        return sp.load_kg;  // half a vertical past a flush support: counted with the span
    };
    double short_end_kg = cantilever(s[0], bm.lo, in_span[0]);
    for (size_t i = 1; i < k; ++i) {
        double L = s[i] - s[i - 1], worst = 0;
        if (L <= 1e-9) continue;
        for (int q = 0; q < kSamples; ++q) {
            double x = L * q / (kSamples - 1), d = 0;
            for (const Load& l : in_span[i])
                d += point_deflection(L, l.x - s[i - 1], l.newtons, x, EI);
            worst = std::max(worst, d);
        }
        out.push_back(
            {plank, s[i - 1], s[i], false, total(in_span[i]) + short_end_kg, worst, L / ratio});
        short_end_kg = 0;
    }
    short_end_kg += cantilever(s[k - 1], bm.hi, in_span[k]);
    if (short_end_kg > 0 && !out.empty()) out.back().load_kg += short_end_kg;
    return out;
}

double wood_newtons(const Shelf& s, int i) {
    return plank_box(s.planks[i], s.plank).volume() * s.wood_density * 1e-6 * kG;
}

// Supports and own loads of horizontal plank i (not yet the loads from the planks above).
Beam own_beam(const Shelf& s, int i) {
    const Plank& p = s.planks[i];
    int a = p.length_axis();
    Beam b{p.center[a] - p.length / 2, p.center[a] + p.length / 2, {}, {}};
    for (const Joint& j : s.joints) {
        if (j.upper != i) continue;
        if (j.kind == JointKind::Rest) b.supports.push_back(s.planks[j.lower].center[a]);
        if (j.kind == JointKind::Butt) b.supports.push_back(j.side > 0 ? b.hi : b.lo);
    }
    std::sort(b.supports.begin(), b.supports.end());
    b.supports.erase(std::unique(b.supports.begin(), b.supports.end(),
                                 [](double x, double y) { return std::abs(x - y) < 1e-6; }),
                     b.supports.end());
    for (size_t k = 0; k < s.items.size(); ++k)
        if (s.item_plank[k] == i) {
            const Box& it = s.items[k].box;
            spread(b.loads, std::max(it.min[a], b.lo), std::min(it.max[a], b.hi),
                   s.items[k].mass_kg * kG);
        }
    spread(b.loads, b.lo, b.hi, wood_newtons(s, i));
    return b;
}

// Top-down: a plank is solved after every plank whose load reaches it (through the verticals
// standing on it and the butt joints against its side).
struct LoadFlow {
    const Shelf& s;
    double EI, ratio;
    std::vector<double> carried;  // N each vertical carries from above (without its own weight)
    std::vector<std::vector<Load>> extra;  // point loads onto each horizontal plank
    std::vector<int> state;                // 0 new, 1 in progress, 2 done
    std::vector<SpanSag> spans;

    LoadFlow(const Shelf& sh, const Material& m)
        : s(sh),
          EI(m.modulus_mpa * sh.plank.width * std::pow(sh.plank.thickness, 3) / 12),
          ratio(m.limit_ratio),
          carried(sh.planks.size(), 0),
          extra(sh.planks.size()),
          state(sh.planks.size(), 0) {}

    void solve(int i) {
        if (state[i] != 0) return;  // done, or a cycle (a butt ring): taken as it stands
        state[i] = 1;
        int a = s.planks[i].length_axis();
        for (const Joint& j : s.joints) {
            if (j.kind == JointKind::Butt && j.lower == i) solve(j.upper);
            if (j.kind == JointKind::Stand && j.lower == i)
                for (const Joint& r : s.joints)
                    if (r.kind == JointKind::Rest && r.lower == j.upper) solve(r.upper);
        }
        Beam b = own_beam(s, i);
        for (const Joint& j : s.joints)
            if (j.kind == JointKind::Stand && j.lower == i)
                b.loads.push_back(
                    {s.planks[j.upper].center[a], carried[j.upper] + wood_newtons(s, j.upper)});
        b.loads.insert(b.loads.end(), extra[i].begin(), extra[i].end());
        std::vector<double> reactions;
        for (SpanSag& sp : solve_beam(b, i, EI, ratio, s.plank.thickness, reactions))
            spans.push_back(sp);
        pass_down(i, b, reactions);
        state[i] = 2;
    }

    void pass_down(int i, const Beam& b, const std::vector<double>& reactions) {
        int a = s.planks[i].length_axis();
        for (const Joint& j : s.joints) {
            if (j.upper != i || (j.kind != JointKind::Rest && j.kind != JointKind::Butt)) continue;
            double x = j.kind == JointKind::Rest ? s.planks[j.lower].center[a]
                                                 : (j.side > 0 ? b.hi : b.lo);
            size_t k = size_t(std::lower_bound(b.supports.begin(), b.supports.end(), x - 1e-6) -
                              b.supports.begin());
            if (k >= reactions.size()) continue;
            double r = reactions[k];
            int shared = 0;  // several joints at one support share its reaction
            for (const Joint& o : s.joints)
                if (o.upper == i && (o.kind == JointKind::Rest || o.kind == JointKind::Butt)) {
                    double y = o.kind == JointKind::Rest ? s.planks[o.lower].center[a]
                                                         : (o.side > 0 ? b.hi : b.lo);
                    if (std::abs(y - x) < 1e-6) ++shared;
                }
            r /= std::max(shared, 1);
            if (j.kind == JointKind::Rest)
                carried[j.lower] += r;
            else
                extra[j.lower].push_back({s.planks[i].center[s.planks[j.lower].length_axis()], r});
        }
    }
};

// A clear column for a vertical plank under plank i at `x` along its length axis: onto the
// highest horizontal plank below that holds its whole foot (aligned when parallel), else the
// floor. Returns false when the column cuts into anything.
bool column_under(const Shelf& s, int i, double x, Plank& v, int& base) {
    const Plank& p = s.planks[i];
    const double T = s.plank.thickness;
    int a = p.length_axis(), w = p.width_axis;
    v = Plank{};
    v.orientation = Orientation::Vertical;
    v.width_axis = w;
    v.center[a] = x;
    v.center[w] = p.center[w];
    double top = p.center.z - T / 2, bottom = 0;
    base = -1;
    Box foot = plank_box(v, s.plank);  // only its x-y extent is used
    for (size_t q = 0; q < s.planks.size(); ++q) {
        const Plank& o = s.planks[q];
        if (int(q) == i || !o.horizontal()) continue;
        Box ob = plank_box(o, s.plank);
        if (ob.max.z > top - 20 || ob.max.z <= bottom) continue;
        bool holds = true;
        for (int k = 0; k < 2; ++k)
            holds = holds && ob.min[k] <= foot.min[k] + 1e-6 && ob.max[k] >= foot.max[k] - 1e-6;
        if (!holds || (o.width_axis == w && std::abs(o.center[w] - p.center[w]) > 1e-6)) continue;
        bottom = ob.max.z;
        base = int(q);
    }
    v.length = top - bottom;
    v.center.z = (top + bottom) / 2;
    if (v.length < 20 || v.length > s.stock.length) return false;
    Box vb = plank_box(v, s.plank);
    return clear_of_all(s, vb, i, base);
}

// A vertical under the middle of the span, or as near it as a clear column allows.
bool prop_span(Shelf& s, const SpanSag& sp) {
    const double T = s.plank.thickness, mid = (sp.from + sp.to) / 2;
    const Plank& p = s.planks[sp.plank];
    int a = p.length_axis();
    double lo_end = p.center[a] - p.length / 2;
    for (double off = 0; off <= sp.span() / 2 - T; off += 5)
        for (int sign : {1, -1}) {
            Plank v;
            int base = -1;
            if (!column_under(s, sp.plank, mid + sign * off, v, base)) continue;
            int id = int(s.planks.size());
            v.id = id;
            s.planks.push_back(v);
            Joint rest{JointKind::Rest, sp.plank, id, -1};
            rest.overhang = v.center[a] - T / 2 - lo_end;  // distance from the plank's min end
            s.joints.push_back(rest);
            s.joints.push_back({JointKind::Stand, id, base, 0});
            s.constraints = shelf_constraints(s);
            return true;
        }
    return false;
}

}  // namespace

int add_sag_pillars(Shelf& s, const Material& m, int max_pillars, int* left) {
    int added = 0;
    std::vector<std::pair<int, double>> refused;  // spans (plank, from) no column can prop
    for (; added < max_pillars; ++added) {
        SagReport r = check_sag(s, m);
        const SpanSag* worst = nullptr;
        for (const SpanSag& sp : r.spans) {
            if (sp.ok() || sp.cantilever) continue;
            bool skip = false;
            for (auto [pl, from] : refused)
                skip = skip || (pl == sp.plank && std::abs(from - sp.from) < 1e-6);
            if (skip) continue;
            if (!worst ||
                sp.deflection_mm / sp.allowed_mm > worst->deflection_mm / worst->allowed_mm)
                worst = &sp;
        }
        if (!worst) break;
        if (!prop_span(s, *worst)) {
            refused.push_back({worst->plank, worst->from});
            --added;
        }
    }
    if (left) {
        *left = 0;
        for (const SpanSag& sp : check_sag(s, m).spans) *left += !sp.ok();
    }
    return added;
}

bool default_material(const std::string& name, Material& out) {
    // Moduli in bending, mean values: pine (Pinus sylvestris, clear wood along the grain) about
    // 9-12 GPa, taken low for knots; 18 mm birch plywood about 7 GPa averaged over its cross
    // plies; MDF 2.5-4 GPa. Densities: 0.50, 0.68 and 0.75 g/cm^3.
    if (name == "pine")
        out = {"pine", 9000, 0.50, 360};
    else if (name == "birch_plywood")
        out = {"birch_plywood", 7000, 0.68, 360};
    else if (name == "mdf")
        out = {"mdf", 3000, 0.75, 360};
    else
        return false;
    return true;
}

Material read_material(const Json& j, const std::string& file) {
    Material m;
    if (j.is_string()) {
        if (!default_material(j.get<std::string>(), m))
            throw InputError(file, "unknown material '" + j.get<std::string>() +
                                       "' (pine, birch_plywood, mdf, or an object)");
        return m;
    }
    if (!j.is_object())
        throw InputError(file,
                         "'material' must be a name or {name, modulus_mpa, density, "
                         "limit_ratio}");
    if (j.contains("name")) {
        if (!j["name"].is_string()) throw InputError(file, "material: 'name' must be a string");
        std::string n = j["name"].get<std::string>();
        if (!default_material(n, m)) m.name = n;
    }
    m.modulus_mpa = get_number_or(j, "modulus_mpa", m.modulus_mpa, "material", file);
    m.density = get_number_or(j, "density", m.density, "material", file);
    m.limit_ratio = get_number_or(j, "limit_ratio", m.limit_ratio, "material", file);
    if (!(m.modulus_mpa > 0 && m.modulus_mpa < 1e6))
        throw InputError(file, "material: 'modulus_mpa' must be in (0, 1e6)");
    if (!(m.density > 0 && m.density < 20))
        throw InputError(file, "material: 'density' must be in (0, 20) g/cm^3");
    if (!(m.limit_ratio >= 10 && m.limit_ratio <= 1e5))
        throw InputError(file, "material: 'limit_ratio' must be in [10, 1e5]");
    return m;
}

Json material_json(const Material& m) {
    return {{"name", m.name},
            {"modulus_mpa", m.modulus_mpa},
            {"density", m.density},
            {"limit_ratio", m.limit_ratio}};
}

SagReport check_sag(const Shelf& s, const Material& m) {
    LoadFlow f(s, m);
    for (size_t i = 0; i < s.planks.size(); ++i)
        if (s.planks[i].horizontal()) f.solve(int(i));
    SagReport r;
    r.spans = std::move(f.spans);
    std::stable_sort(r.spans.begin(), r.spans.end(),
                     [](const SpanSag& a, const SpanSag& b) { return a.plank < b.plank; });
    for (const SpanSag& sp : r.spans) {
        r.ok = r.ok && sp.ok();
        r.worst_ratio = std::max(r.worst_ratio, sp.deflection_mm / std::max(sp.allowed_mm, 1e-12));
    }
    return r;
}

int prop_sagging_spans(Shelf& s, int* left) {
    int added = add_sag_pillars(s, s.material, 20, left);
    for (size_t i = 0; i < s.planks.size(); ++i) s.planks[i].id = int(i);
    s.constraints = shelf_constraints(s);
    return added;
}

Json sag_json(const SagReport& r) {
    auto round1 = [](double v) { return std::round(v * 100) / 100; };
    Json spans = Json::array();
    for (const SpanSag& sp : r.spans)
        spans.push_back({{"plank", sp.plank},
                         {"kind", sp.cantilever ? "cantilever" : "span"},
                         {"from_mm", round1(sp.from)},
                         {"to_mm", round1(sp.to)},
                         {"span_mm", round1(sp.span())},
                         {"load_kg", round1(sp.load_kg)},
                         {"deflection_mm", std::round(sp.deflection_mm * 1e4) / 1e4},
                         {"allowed_mm", std::round(sp.allowed_mm * 1e4) / 1e4},
                         {"ok", sp.ok()}});
    return {
        {"ok", r.ok}, {"worst_ratio", std::round(r.worst_ratio * 1000) / 1000}, {"spans", spans}};
}

}  // namespace fab::shelf
