// The only Gecode translation unit.
#include "mechanism/depth_csp.h"

#include <gecode/int.hh>
#include <gecode/minimodel.hh>
#include <gecode/search.hh>

#include <algorithm>
#include <memory>
#include <set>

#include "core/progress.h"

namespace fab::mechanism {

namespace {

using namespace Gecode;

enum class RuleKind { Inclusion, LayerO, LayerH, Interact, Axle };
struct Rule {
    RuleKind kind;
    int a, b;
    std::vector<int> others = {};  // Axle: the coverers (b is the first)
};

std::vector<Rule> rules_of(const LayoutGraph& g, const CspParams& params) {
    std::vector<Rule> rules;
    std::set<std::pair<int, int>> incl;
    for (const Inclusion& i : g.inclusions) incl.insert({i.outer, i.inner});
    if (g.chassis >= 0 && params.chassis_includes_all)
        for (int v = 0; v < g.nodes; ++v)
            if (v != g.chassis) incl.insert({g.chassis, v});
    for (auto [o, i] : incl) rules.push_back({RuleKind::Inclusion, o, i});
    for (const Layering& l : g.layerings)
        rules.push_back({l.kind == EdgeKind::H ? RuleKind::LayerH : RuleKind::LayerO, l.a, l.b});
    for (auto [a, b] : g.interactions) rules.push_back({RuleKind::Interact, a, b});
    for (const AxleRule& r : params.axle_holds)
        if (!r.coverers.empty()) rules.push_back({RuleKind::Axle, r.node, r.coverers.front(), r.coverers});
    return rules;
}

// Outer parts first: the branching order.
std::vector<int> topological(int n, const std::vector<Rule>& rules) {
    std::vector<int> indeg(n, 0), order;
    std::vector<std::vector<int>> ch(n);
    for (const Rule& r : rules)
        if (r.kind == RuleKind::Inclusion) ch[r.a].push_back(r.b), ++indeg[r.b];
    std::vector<int> ready;
    for (int v = n - 1; v >= 0; --v)
        if (indeg[v] == 0) ready.push_back(v);
    while (!ready.empty()) {
        int v = ready.back();
        ready.pop_back();
        order.push_back(v);
        for (int c : ch[v])
            if (--indeg[c] == 0) ready.push_back(c);
    }
    for (int v = 0; v < n; ++v)
        if (std::find(order.begin(), order.end(), v) == order.end()) order.push_back(v);
    return order;
}

int longest(const std::vector<std::vector<int>>& next, int v, int guard = 0) {
    if (guard > static_cast<int>(next.size())) return 0;  // cycles cannot occur; be safe anyway
    int best = 0;
    for (int c : next[v]) best = std::max(best, 1 + longest(next, c, guard + 1));
    return best;
}

class DepthSpace : public IntMinimizeSpace {
public:
    IntVarArray l, h, size;  // size = h − l + 1 = |I(P)|
    IntVar total;

    DepthSpace(int n, const std::vector<Rule>& rules, const std::vector<int>& order)
        : l(*this, n, 0, 2 * n), h(*this, n, 0, 2 * n), size(*this, n, 1, 2 * n + 1),
          total(*this, n, n * (2 * n + 1)) {
        for (int i = 0; i < n; ++i) rel(*this, h[i] == l[i] + size[i] - 1);
        for (const Rule& r : rules) {
            IntVar la = l[r.a], ha = h[r.a], lb = l[r.b], hb = h[r.b];
            switch (r.kind) {
                case RuleKind::Inclusion:
                    rel(*this, la < lb);
                    rel(*this, ha > hb);
                    rel(*this, size[r.a] >= size[r.b] + 2);  // implied; strengthens the bound
                    break;
                case RuleKind::LayerO: rel(*this, (la > hb + 1) || (lb > ha + 1)); break;
                case RuleKind::LayerH: rel(*this, (la == hb + 1) || (lb == ha + 1)); break;
                case RuleKind::Interact:
                    rel(*this, (la == lb) || (la == hb) || (ha == lb) || (ha == hb));
                    break;
                case RuleKind::Axle: {
                    // No coverer in layer la − 1, or none in layer ha + 1.
                    BoolVarArgs below, above;
                    for (int v : r.others) {
                        below << expr(*this, l[v] > la - 1 || h[v] < la - 1);
                        above << expr(*this, l[v] > ha + 1 || h[v] < ha + 1);
                    }
                    BoolVar free_below(*this, 0, 1), free_above(*this, 0, 1);
                    rel(*this, BOT_AND, below, free_below);
                    rel(*this, BOT_AND, above, free_above);
                    rel(*this, free_below || free_above);
                    break;
                }
            }
        }
        // Implied bounds that help the search: a part including a chain of d parts spans at
        // least 2d + 1 layers, and a part below a chain of a ancestors starts at layer a or later.
        std::vector<std::vector<int>> ch(n), pa(n);
        for (const Rule& r : rules)
            if (r.kind == RuleKind::Inclusion) ch[r.a].push_back(r.b), pa[r.b].push_back(r.a);
        for (int i = 0; i < n; ++i) {
            int d = longest(ch, i), a = longest(pa, i);
            rel(*this, size[i] >= 2 * d + 1);
            rel(*this, l[i] >= a);
        }
        rel(*this, min(l) == 0);  // depth is translation invariant
        linear(*this, size, IRT_EQ, total);
        IntVarArgs vars;
        for (int v : order) vars << size[v] << l[v];
        branch(*this, vars, INT_VAR_NONE(), INT_VAL_MIN());
    }
    DepthSpace(DepthSpace& s) : IntMinimizeSpace(s) {
        l.update(*this, s.l);
        h.update(*this, s.h);
        size.update(*this, s.size);
        total.update(*this, s.total);
    }
    Space* copy() override { return new DepthSpace(*this); }
    IntVar cost() const override { return total; }
};

enum class Feasibility { Yes, No, Unknown };

Feasibility feasible(int n, const std::vector<Rule>& rules, double seconds) {
    auto root = std::make_unique<DepthSpace>(n, rules, topological(n, rules));
    Search::TimeStop stop(static_cast<unsigned long>(seconds * 1000));
    Search::Options o;
    o.stop = &stop;
    DFS<DepthSpace> e(root.get(), o);
    std::unique_ptr<DepthSpace> s(e.next());
    if (s) return Feasibility::Yes;
    return e.stopped() ? Feasibility::Unknown : Feasibility::No;
}

const char* rule_name(RuleKind k) {
    switch (k) {
        case RuleKind::Inclusion: return "includes";
        case RuleKind::LayerO: return "layered (overlap) with";
        case RuleKind::LayerH: return "layered (hinge) with";
        case RuleKind::Interact: return "interacts with";
        case RuleKind::Axle: return "needs a chassis layer next to it, free of";
    }
    return "?";
}

}  // namespace

DepthLayout solve_depths(const LayoutGraph& graph, const std::vector<std::string>& names,
                         const CspParams& params) {
    Stopwatch sw;
    DepthLayout out;
    const int n = graph.nodes;
    if (n == 0) {
        out.feasible = out.optimal = true;
        return out;
    }
    std::vector<Rule> rules = rules_of(graph, params);
    auto root = std::make_unique<DepthSpace>(n, rules, topological(n, rules));
    Search::TimeStop stop(static_cast<unsigned long>(std::max(0.001, params.seconds) * 1000));
    Search::Options o;
    o.stop = &stop;
    BAB<DepthSpace> engine(root.get(), o);
    std::unique_ptr<DepthSpace> best;
    while (DepthSpace* s = engine.next()) {
        best.reset(s);
        ++out.solutions;
    }
    out.timed_out = engine.stopped();
    out.search_nodes = static_cast<long>(engine.statistics().node);
    if (best) {
        out.feasible = true;
        out.optimal = !out.timed_out;
        for (int i = 0; i < n; ++i) {
            out.l.push_back(best->l[i].val());
            out.h.push_back(best->h[i].val());
        }
        out.total = best->total.val();
        out.lower_bound = out.optimal ? out.total : interval_lower_bound(graph);
    } else {
        // Deletion filter (within explain_seconds): drop every rule whose removal keeps the
        // problem infeasible. After a time-out the checks are short, so the set may be larger
        // than minimal.
        const double per_check = out.timed_out ? 0.3 : 1.0;
        Stopwatch budget;
        std::vector<Rule> core = rules;
        for (size_t k = 0; k < core.size();) {
            if (budget.seconds() > params.explain_seconds) break;
            std::vector<Rule> trial = core;
            trial.erase(trial.begin() + static_cast<long>(k));
            if (feasible(n, trial, per_check) == Feasibility::No) core.swap(trial);
            else ++k;
        }
        std::set<int> parts;
        for (const Rule& r : core) {
            parts.insert(r.a);
            parts.insert(r.b);
            out.conflict_rules.push_back(names[r.a] + " " + rule_name(r.kind) + " " + names[r.b]);
        }
        out.conflict.assign(parts.begin(), parts.end());
    }
    out.seconds = sw.seconds();
    return out;
}

}  // namespace fab::mechanism
