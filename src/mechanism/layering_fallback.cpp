// The fallback of the depth CSP: every part on a layer of its own, placed greedily so that
// overlapping parts keep a free layer between them, hinged parts sit on distinct layers (next to
// each other where possible: the pin then crosses no other layer) and touching parts share a layer
// where they can. A layer above everything placed satisfies the first two rules, so it always
// ends, after n × (layers + 2) tests per rule.
#include <algorithm>
#include <set>

#include "core/progress.h"
#include "mechanism/depth_csp.h"

namespace fab::mechanism {

namespace {

enum class Need { None, Interact, Hinge, Gap };  // stronger needs win for a pair

struct Rules {
    std::vector<std::vector<std::pair<int, Need>>> of;  // per node: (other, need)
};

Rules rules_between_parts(const LayoutGraph& g) {
    std::vector<std::vector<Need>> need(g.nodes, std::vector<Need>(g.nodes, Need::None));
    auto put = [&](int a, int b, Need n) {
        if (a == g.chassis || b == g.chassis || a == b) return;
        need[a][b] = need[b][a] = std::max(need[a][b], n);
    };
    for (const Inclusion& i : g.inclusions)
        put(i.outer, i.inner, i.kind == EdgeKind::H ? Need::Hinge : Need::Gap);
    for (const Layering& l : g.layerings)
        put(l.a, l.b, l.kind == EdgeKind::H ? Need::Hinge : Need::Gap);
    for (auto [a, b] : g.interactions) put(a, b, Need::Interact);
    Rules r;
    r.of.resize(g.nodes);
    for (int a = 0; a < g.nodes; ++a)
        for (int b = 0; b < g.nodes; ++b)
            if (need[a][b] != Need::None) r.of[a].push_back({b, need[a][b]});
    return r;
}

// Breadth-first from the most constrained part, so related parts are placed one after another.
std::vector<int> placement_order(const LayoutGraph& g, const Rules& r) {
    std::vector<int> by_degree;
    for (int v = 0; v < g.nodes; ++v)
        if (v != g.chassis) by_degree.push_back(v);
    std::stable_sort(by_degree.begin(), by_degree.end(),
                     [&](int a, int b) { return r.of[a].size() > r.of[b].size(); });
    std::vector<int> order;
    std::vector<char> seen(g.nodes, 0);
    for (int s : by_degree) {
        if (seen[s]) continue;
        seen[s] = 1;
        for (size_t head = order.size(), k = (order.push_back(s), head); k < order.size(); ++k)
            for (auto [u, need] : r.of[order[k]])
                if (!seen[u]) seen[u] = 1, order.push_back(u);
    }
    return order;
}

}  // namespace

int interval_lower_bound(const LayoutGraph& g) {
    std::vector<std::vector<int>> children(g.nodes);
    for (const Inclusion& i : g.inclusions) children[i.outer].push_back(i.inner);
    if (g.chassis >= 0)
        for (int v = 0; v < g.nodes; ++v)
            if (v != g.chassis) children[g.chassis].push_back(v);
    int bound = 0;
    for (int v = 0; v < g.nodes; ++v) bound += 2 * longest_path(children, v) + 1;
    return bound;
}

DepthLayout greedy_layering(const LayoutGraph& g, const std::vector<std::string>& names,
                            std::vector<std::string>& dropped) {
    Stopwatch sw;
    DepthLayout out;
    const Rules rules = rules_between_parts(g);
    std::vector<int> layer(g.nodes, -1);
    int top = -1;
    for (int v : placement_order(g, rules)) {
        int best = -1;
        long best_score = -1;
        for (int L = 0; L <= top + 2; ++L) {
            long score = 0;
            bool ok = true;
            for (auto [u, need] : rules.of[v]) {
                if (layer[u] < 0) continue;
                const int d = std::abs(L - layer[u]);
                if ((need == Need::Gap && d < 2) || (need == Need::Hinge && d == 0)) ok = false;
                if (need == Need::Interact && d == 0) score += 1000;
                if (need == Need::Hinge && d == 1) score += 10;
            }
            if (ok && score > best_score) best = L, best_score = score;
        }
        layer[v] = best;
        top = std::max(top, best);
    }
    std::set<std::pair<int, int>> apart;
    for (int v = 0; v < g.nodes; ++v)
        for (auto [u, need] : rules.of[v])
            if (need == Need::Interact && layer[u] != layer[v] && u > v) apart.insert({v, u});
    for (auto [a, b] : apart)
        dropped.push_back(names[a] + " and " + names[b] + " touch but lie on different layers");
    const int shift = g.chassis >= 0 ? 1 : 0;
    out.l.assign(g.nodes, 0);
    out.h.assign(g.nodes, 0);
    for (int v = 0; v < g.nodes; ++v) {
        if (v == g.chassis) continue;
        out.l[v] = out.h[v] = layer[v] + shift;
    }
    if (g.chassis >= 0) out.l[g.chassis] = 0, out.h[g.chassis] = top + 2;
    for (int v = 0; v < g.nodes; ++v) out.total += out.h[v] - out.l[v] + 1;
    out.feasible = true;
    out.greedy = true;
    // Every part takes a layer and the chassis, around them, three: no layering does better.
    out.lower_bound = g.nodes + (g.chassis >= 0 ? 2 : 0);
    out.seconds = sw.seconds();
    return out;
}

}  // namespace fab::mechanism
