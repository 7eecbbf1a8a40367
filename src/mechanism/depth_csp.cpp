// The only Gecode translation unit.
#include "mechanism/depth_csp.h"

#include <algorithm>
#include <gecode/int.hh>
#include <gecode/minimodel.hh>
#include <gecode/search.hh>
#include <map>
#include <memory>
#include <numeric>
#include <random>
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
    EdgeKind edge = EdgeKind::O;   // Inclusion: the edge it orients (the fallback's need)
};

// Some nodes and the rules among them, in local indices 0..n−1.
struct Problem {
    int n = 0;
    std::vector<Rule> rules;
    std::vector<int> nodes;  // local → graph node
    int cap = -1;            // ≥ 0: no h above it (the chassis trade-off)
    bool learn = false;      // branch on the most failing parts first (restarts), not in order
};

std::vector<Rule> rules_of(const LayoutGraph& g, const CspParams& params) {
    std::vector<Rule> rules;
    std::map<std::pair<int, int>, EdgeKind> incl;
    for (const Inclusion& i : g.inclusions) incl.insert({{i.outer, i.inner}, i.kind});
    if (g.chassis >= 0 && params.chassis_includes_all)
        for (int v = 0; v < g.nodes; ++v)
            if (v != g.chassis) incl.insert({{g.chassis, v}, EdgeKind::H});
    for (auto [pair, kind] : incl)
        rules.push_back({RuleKind::Inclusion, pair.first, pair.second, {}, kind});
    for (const Layering& l : g.layerings)
        rules.push_back({l.kind == EdgeKind::H ? RuleKind::LayerH : RuleKind::LayerO, l.a, l.b});
    for (auto [a, b] : g.interactions) rules.push_back({RuleKind::Interact, a, b});
    for (const AxleRule& r : params.axle_holds)
        if (!r.coverers.empty())
            rules.push_back({RuleKind::Axle, r.node, r.coverers.front(), r.coverers});
    return rules;
}

std::vector<int> nodes_of(const Rule& r) {
    std::vector<int> v{r.a, r.b};
    v.insert(v.end(), r.others.begin(), r.others.end());
    return v;
}

int find_root(std::vector<int>& parent, int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

// The parts that share no rule, as separate problems, smallest first; the chassis (which
// includes every part) is left out and placed around them (assemble). `whole`: one problem.
std::vector<Problem> split(const LayoutGraph& g, const std::vector<Rule>& rules, bool whole,
                           bool chassis_apart) {
    const int n = g.nodes;
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (const Rule& r : rules) {
        std::vector<int> v = nodes_of(r);
        const bool chassis_rule = std::find(v.begin(), v.end(), g.chassis) != v.end();
        if (chassis_rule && chassis_apart) continue;
        for (int x : v) parent[find_root(parent, x)] = find_root(parent, v[0]);
    }
    std::map<int, Problem> by_root;
    std::vector<int> local(n, -1);
    for (int v = 0; v < n; ++v) {
        if (chassis_apart && v == g.chassis) continue;
        Problem& p = by_root[whole ? 0 : find_root(parent, v)];
        local[v] = p.n++;
        p.nodes.push_back(v);
    }
    for (const Rule& r : rules) {
        std::vector<int> v = nodes_of(r);
        if (chassis_apart && std::find(v.begin(), v.end(), g.chassis) != v.end()) continue;
        Rule lr = r;
        lr.a = local[r.a], lr.b = local[r.b];
        for (int& o : lr.others) o = local[o];
        by_root[whole ? 0 : find_root(parent, r.a)].rules.push_back(lr);
    }
    std::vector<Problem> out;
    for (auto& [root, p] : by_root) out.push_back(std::move(p));
    std::stable_sort(out.begin(), out.end(),
                     [](const Problem& a, const Problem& b) { return a.n < b.n; });
    return out;
}

std::vector<std::vector<int>> inclusion_children(const Problem& p, bool inner_to_outer = false) {
    std::vector<std::vector<int>> ch(p.n);
    for (const Rule& r : p.rules)
        if (r.kind == RuleKind::Inclusion)
            (inner_to_outer ? ch[r.b] : ch[r.a]).push_back(inner_to_outer ? r.a : r.b);
    return ch;
}

// Outer parts first: the branching order.
std::vector<int> topological(const Problem& p) {
    std::vector<std::vector<int>> ch = inclusion_children(p);
    std::vector<int> indeg(p.n, 0), order;
    for (const auto& c : ch)
        for (int v : c) ++indeg[v];
    std::vector<int> ready;
    for (int v = p.n - 1; v >= 0; --v)
        if (indeg[v] == 0) ready.push_back(v);
    while (!ready.empty()) {
        int v = ready.back();
        ready.pop_back();
        order.push_back(v);
        for (int c : ch[v])
            if (--indeg[c] == 0) ready.push_back(c);
    }
    for (int v = 0; v < p.n; ++v)
        if (std::find(order.begin(), order.end(), v) == order.end()) order.push_back(v);
    return order;
}

// The part kept in the lower half of the mirror symmetry: an innermost part with most rules (the
// outermost may span everything, where the mirror constraint holds trivially).
int mirror_anchor(const Problem& p) {
    std::vector<std::vector<int>> ch = inclusion_children(p);
    std::vector<int> degree(p.n, 0);
    for (const Rule& r : p.rules) ++degree[r.a], ++degree[r.b];
    int best = 0;
    for (int v = 1; v < p.n; ++v) {
        auto key = [&](int x) { return std::make_pair(ch[x].empty(), degree[x]); };
        if (key(v) > key(best)) best = v;
    }
    return best;
}

class DepthSpace : public IntMinimizeSpace {
  public:
    IntVarArray l, h, size;  // size = h − l + 1 = |I(P)|
    IntVar total, height;    // Σ size; the top layer

    explicit DepthSpace(const Problem& p)
        : l(*this, p.n, 0, top(p)),
          h(*this, p.n, 0, top(p)),
          size(*this, p.n, 1, top(p) + 1),
          total(*this, p.n, p.n * (top(p) + 1)),
          height(*this, 0, p.cap >= 0 ? p.cap : top(p)) {
        for (int i = 0; i < p.n; ++i) rel(*this, h[i] == l[i] + size[i] - 1);
        for (const Rule& r : p.rules) post(r);
        implied_bounds(p);
        rel(*this, min(l) == 0);  // depth is translation invariant
        max(*this, h, height);
        const int m = mirror_anchor(p);  // ... and mirror symmetric: m in the lower half
        rel(*this, l[m] + h[m] <= height);
        linear(*this, size, IRT_EQ, total);
        IntVarArgs vars;
        for (int v : topological(p)) vars << size[v] << l[v];
        if (p.learn)
            branch(*this, vars, INT_VAR_AFC_SIZE_MAX(0.99), INT_VAL_MIN());
        else
            branch(*this, vars, INT_VAR_NONE(), INT_VAL_MIN());
    }
    DepthSpace(DepthSpace& s) : IntMinimizeSpace(s) {
        l.update(*this, s.l);
        h.update(*this, s.h);
        size.update(*this, s.size);
        total.update(*this, s.total);
        height.update(*this, s.height);
    }
    Space* copy() override { return new DepthSpace(*this); }
    IntVar cost() const override { return total; }

  private:
    // Thesis: [0, 2N]. Wider: a part's interval has two ends, and no rule needs more than one
    // free layer between ends, so 4N layers hold a layout whenever one exists (N parts, each 3
    // thick, layered apart, need 4N − 1).
    static int top(const Problem& p) { return 4 * p.n; }

    void post(const Rule& r) {
        IntVar la = l[r.a], ha = h[r.a], lb = l[r.b], hb = h[r.b];
        switch (r.kind) {
            case RuleKind::Inclusion:
                rel(*this, la < lb);
                rel(*this, ha > hb);
                rel(*this, size[r.a] >= size[r.b] + 2);  // implied; strengthens the bound
                break;
            case RuleKind::LayerO:
                rel(*this, (la > hb + 1) || (lb > ha + 1));
                break;
            case RuleKind::LayerH:
                rel(*this, (la == hb + 1) || (lb == ha + 1));
                break;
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

    // A part including a chain of d parts spans at least 2d + 1 layers, and a part below a chain
    // of a ancestors starts at layer a or later.
    void implied_bounds(const Problem& p) {
        const auto ch = inclusion_children(p), pa = inclusion_children(p, true);
        for (int i = 0; i < p.n; ++i) {
            rel(*this, size[i] >= 2 * longest_path(ch, i) + 1);
            rel(*this, l[i] >= longest_path(pa, i));
        }
    }
};

// Stops a search after `fails` failures or at `deadline` seconds of `clock`.
class Limit : public Search::Stop {
  public:
    Limit(long fails, const Stopwatch& clock, double deadline)
        : fails_(fails), clock_(clock), deadline_(deadline) {}
    bool stop(const Search::Statistics& s, const Search::Options&) override {
        return static_cast<long>(s.fail) > fails_ || clock_.seconds() > deadline_;
    }

  private:
    long fails_;
    const Stopwatch& clock_;
    double deadline_;
};

struct Solved {
    std::vector<int> l, h;
    int total = -1;          // < 0: none found
    bool exhausted = false;  // the search finished: the best is optimal (or there is none)
    long nodes = 0, fails = 0, solutions = 0;
};

// Only the parts in `free` may move from `keep`'s layout, which must be beaten.
struct Neighbourhood {
    const Solved* keep = nullptr;
    std::vector<char> free;
};

Solved branch_and_bound(const Problem& p, long fails, const Stopwatch& clock, double deadline,
                        const Neighbourhood& nb = {}) {
    Solved out;
    auto root = std::make_unique<DepthSpace>(p);
    if (nb.keep) {
        for (int v = 0; v < p.n; ++v)
            if (!nb.free[v]) rel(*root, root->l[v] == nb.keep->l[v] && root->h[v] == nb.keep->h[v]);
        rel(*root, root->total < nb.keep->total);
    }
    Limit stop(fails, clock, deadline);
    Search::Options o;
    o.stop = &stop;
    BAB<DepthSpace> engine(root.get(), o);
    std::unique_ptr<DepthSpace> best;
    while (DepthSpace* s = engine.next()) {
        best.reset(s);
        ++out.solutions;
    }
    out.exhausted = !engine.stopped();
    out.nodes = static_cast<long>(engine.statistics().node);
    out.fails = static_cast<long>(engine.statistics().fail);
    if (best) {
        for (int i = 0; i < p.n; ++i) {
            out.l.push_back(best->l[i].val());
            out.h.push_back(best->h[i].val());
        }
        out.total = best->total.val();
    }
    return out;
}

std::vector<std::vector<int>> rule_neighbours(const Problem& p) {
    std::vector<std::set<int>> adj(p.n);
    for (const Rule& r : p.rules) {
        std::vector<int> v = nodes_of(r);
        for (int x : v)
            for (int y : v)
                if (x != y) adj[x].insert(y);
    }
    std::vector<std::vector<int>> out(p.n);
    for (int v = 0; v < p.n; ++v) out[v].assign(adj[v].begin(), adj[v].end());
    return out;
}

// `k` parts connected through rules, breadth first from a random one.
std::vector<char> connected_set(const std::vector<std::vector<int>>& adj, int k,
                                std::mt19937& rng) {
    const int n = static_cast<int>(adj.size());
    std::vector<char> in(n, 0);
    std::vector<int> queue{static_cast<int>(rng() % static_cast<unsigned>(n))};
    in[queue[0]] = 1;
    for (size_t head = 0; static_cast<int>(queue.size()) < k; ++head) {
        if (head == queue.size()) {  // a disconnected rest (axle rules only): jump
            int v = static_cast<int>(rng() % static_cast<unsigned>(n));
            while (in[v]) v = (v + 1) % n;
            in[v] = 1, queue.push_back(v);
            continue;
        }
        std::vector<int> next = adj[queue[head]];
        std::shuffle(next.begin(), next.end(), rng);
        for (int u : next)
            if (!in[u] && static_cast<int>(queue.size()) < k) in[u] = 1, queue.push_back(u);
    }
    return in;
}

struct SolveStats {
    long nodes = 0, fails = 0, solutions = 0, improvements = 0;
    void add(const Solved& s) { nodes += s.nodes, fails += s.fails, solutions += s.solutions; }
};

// Large neighbourhood search from `best`: free k connected parts, keep the rest, branch and bound
// below best. A neighbourhood searched to the end grows (it holds nothing better); one cut by its
// limit shrinks. With every part free, a finished search proves `best` optimal.
void improve(const Problem& p, Solved& best, long fails, const Stopwatch& clock, double deadline,
             unsigned seed, SolveStats& stats) {
    const auto adj = rule_neighbours(p);
    std::mt19937 rng(seed);
    const long per_step = 300;
    int k = std::min(p.n, 6);
    for (long spent = 0; spent < fails && clock.seconds() < deadline;) {
        Neighbourhood nb{&best, connected_set(adj, k, rng)};
        Solved s = branch_and_bound(p, per_step, clock, deadline, nb);
        spent += s.fails + 1;
        stats.add(s);
        if (s.total >= 0) {
            const bool proven = s.exhausted && k == p.n;
            best = s;
            best.exhausted = proven;
            ++stats.improvements;
            if (proven) return;
        } else if (s.exhausted && k == p.n) {
            best.exhausted = true;
            return;
        } else {
            k = s.exhausted ? std::min(p.n, k + 1 + k / 4) : std::max(2, k - 1);
        }
    }
}

// A first layout by restarts (Luby cutoffs): branching on the parts whose rules fail most, as
// learnt over the restarts, gets out of the early choices a depth-first descent is stuck with.
Solved restarted(const Problem& p, long fails, const Stopwatch& clock, double deadline) {
    Problem q = p;
    q.learn = true;
    auto root = std::make_unique<DepthSpace>(q);
    Limit stop(fails, clock, deadline);
    Search::Options o;
    o.stop = &stop;
    o.cutoff = Search::Cutoff::luby(50);
    RBS<DepthSpace, DFS> engine(root.get(), o);
    std::unique_ptr<DepthSpace> s(engine.next());
    Solved out;
    out.nodes = static_cast<long>(engine.statistics().node);
    out.fails = static_cast<long>(engine.statistics().fail);
    if (s)
        for (int i = 0; i < p.n; ++i)
            out.l.push_back(s->l[i].val()), out.h.push_back(s->h[i].val());
    if (s) out.total = s->total.val();
    return out;
}

// Branch and bound from the greedy descent's first solution (outer parts first, thinnest and
// lowest first) on a third of the work; when that finds none, restarts for a first layout and
// branch and bound below it; large neighbourhood search on the rest when unfinished.
Solved solve_problem(const Problem& p, long fails, const Stopwatch& clock, double deadline,
                     unsigned seed, SolveStats& stats) {
    Solved s = branch_and_bound(p, fails / 3, clock, deadline);
    stats.add(s);
    if (!s.exhausted && s.total < 0) {
        Solved first = restarted(p, fails / 3, clock, deadline);
        stats.add(first);
        if (first.total >= 0) {
            s = first;
            Neighbourhood all{&first, std::vector<char>(p.n, 1)};
            Solved better = branch_and_bound(p, fails / 6, clock, deadline, all);
            stats.add(better);
            if (better.total >= 0) s = better;
            s.exhausted = better.exhausted;
        }
    }
    if (!s.exhausted && s.total >= 0)
        improve(p, s, fails - stats.fails, clock, deadline, seed, stats);
    return s;
}

// The top layer of s moved to start at 0.
int top_of(const Solved& s) {
    if (s.h.empty()) return 0;
    return *std::max_element(s.h.begin(), s.h.end()) - *std::min_element(s.l.begin(), s.l.end());
}

// The fewest layers a layout of p can span: its longest inclusion chain, 2 for a hinge layering,
// 3 for an overlap layering.
int height_bound(const Problem& p) {
    const auto ch = inclusion_children(p);
    int layers = 1;
    for (int v = 0; v < p.n; ++v) layers = std::max(layers, 2 * longest_path(ch, v) + 1);
    for (const Rule& r : p.rules)
        layers = std::max(layers, r.kind == RuleKind::LayerO   ? 3
                                  : r.kind == RuleKind::LayerH ? 2
                                                               : 1);
    return layers;
}

// Σ (2·depth + 1) over the inclusion chains.
int chain_bound(const Problem& p) {
    const auto ch = inclusion_children(p);
    int bound = 0;
    for (int v = 0; v < p.n; ++v) bound += 2 * longest_path(ch, v) + 1;
    return bound;
}

// With the chassis apart, Σ|I| also counts the chassis, as tall as the tallest component: a cap
// on the tallest components' height may cost them less than it saves the chassis. From the
// uncapped optima, lower the cap one layer at a time while it can still pay. True when the
// result is proven optimal (every capped search finished).
bool trade_height(const std::vector<Problem>& problems, std::vector<Solved>& solved, long fails,
                  const Stopwatch& clock, double deadline, SolveStats& stats) {
    auto sum = [](const std::vector<Solved>& v) {
        int s = 0;
        for (const Solved& x : v) s += x.total;
        return s;
    };
    auto tallest = [](const std::vector<Solved>& v) {
        int t = 0;
        for (const Solved& x : v) t = std::max(t, top_of(x));
        return t;
    };
    int floor = 0;
    for (const Problem& p : problems) floor = std::max(floor, height_bound(p) - 1);
    int best = sum(solved) + tallest(solved);
    std::vector<Solved> current = solved;
    for (int cap = tallest(solved) - 1; cap >= floor; --cap) {
        for (size_t i = 0; i < problems.size(); ++i) {
            if (top_of(current[i]) <= cap) continue;  // its optimum fits under the cap
            Problem q = problems[i];
            q.cap = cap;
            const long before = stats.fails;
            Solved s = branch_and_bound(q, fails, clock, deadline);
            stats.add(s);
            fails -= stats.fails - before;
            if (!s.exhausted) return false;
            if (s.total < 0) return true;  // nothing this low: the best stands
            current[i] = s;
        }
        if (sum(current) + cap < best) best = sum(current) + cap, solved = current;
        if (sum(current) + floor >= best) return true;  // lower caps cost at least as much
    }
    return true;
}

// One layer per part (layering_fallback.cpp) for a component with no layout found.
Solved fallback_layering(const Problem& p, const std::vector<std::string>& names,
                         std::vector<std::string>& dropped) {
    LayoutGraph sub;
    sub.nodes = p.n;
    for (const Rule& r : p.rules) {
        if (r.kind == RuleKind::Inclusion) sub.inclusions.push_back({r.a, r.b, r.edge});
        if (r.kind == RuleKind::LayerO) sub.layerings.push_back({r.a, r.b, EdgeKind::O});
        if (r.kind == RuleKind::LayerH) sub.layerings.push_back({r.a, r.b, EdgeKind::H});
        if (r.kind == RuleKind::Interact) sub.interactions.push_back({r.a, r.b});
    }
    std::vector<std::string> local;
    for (int v : p.nodes) local.push_back(names[v]);
    DepthLayout d = greedy_layering(sub, local, dropped);
    Solved s;
    s.l = d.l, s.h = d.h, s.total = d.total;
    return s;
}

enum class Feasibility { Yes, No, Unknown };

Feasibility feasible(const Problem& p, double seconds) {
    auto root = std::make_unique<DepthSpace>(p);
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
        case RuleKind::Inclusion:
            return "includes";
        case RuleKind::LayerO:
            return "layered (overlap) with";
        case RuleKind::LayerH:
            return "layered (hinge) with";
        case RuleKind::Interact:
            return "interacts with";
        case RuleKind::Axle:
            return "needs a chassis layer next to it, free of";
    }
    return "?";
}

// Deletion filter (within `seconds`): drop every rule whose removal keeps the problem
// infeasible. After a time-out the checks are short, so the set may be larger than minimal.
void explain(const Problem& p, const std::vector<std::string>& names, double seconds, bool cut,
             DepthLayout& out) {
    const double per_check = cut ? 0.3 : 1.0;
    Stopwatch budget;
    Problem core = p;
    for (size_t k = 0; k < core.rules.size() && budget.seconds() < seconds;) {
        Problem trial = core;
        trial.rules.erase(trial.rules.begin() + static_cast<long>(k));
        if (feasible(trial, per_check) == Feasibility::No)
            core.rules.swap(trial.rules);
        else
            ++k;
    }
    std::set<int> parts(out.conflict.begin(), out.conflict.end());
    for (const Rule& r : core.rules) {
        parts.insert(p.nodes[r.a]);
        parts.insert(p.nodes[r.b]);
        out.conflict_rules.push_back(names[p.nodes[r.a]] + " " + rule_name(r.kind) + " " +
                                     names[p.nodes[r.b]]);
    }
    out.conflict.assign(parts.begin(), parts.end());
}

// The chassis can be placed around the components when its only rules are its inclusions.
bool chassis_apart(const LayoutGraph& g, const std::vector<Rule>& rules, const CspParams& params) {
    if (!params.split_components || g.chassis < 0 || !params.chassis_includes_all) return false;
    for (const Rule& r : rules) {
        std::vector<int> v = nodes_of(r);
        const bool on_chassis = std::find(v.begin(), v.end(), g.chassis) != v.end();
        if (on_chassis && !(r.kind == RuleKind::Inclusion && r.a == g.chassis)) return false;
    }
    return true;
}

struct Outcome {
    Problem problem;
    Solved solved;
    bool fell_back = false;
};

// Each component on its share (by parts) of the time and work left, smallest first.
std::vector<Outcome> solve_all(std::vector<Problem> problems, const CspParams& params,
                               const Stopwatch& clock, SolveStats& stats) {
    int parts_left = 0;
    for (const Problem& p : problems) parts_left += p.n;
    std::vector<Outcome> out;
    for (size_t i = 0; i < problems.size(); ++i) {
        const double share = static_cast<double>(problems[i].n) / parts_left;
        const double deadline = clock.seconds() + (params.seconds - clock.seconds()) * share;
        const long fails = std::max(
            1000L, static_cast<long>(static_cast<double>(params.fails - stats.fails) * share));
        Solved s = solve_problem(problems[i], fails, clock, deadline,
                                 params.seed + static_cast<unsigned>(i), stats);
        parts_left -= problems[i].n;
        out.push_back({std::move(problems[i]), std::move(s)});
    }
    return out;
}

// Components side by side in depth (they share no rule), the chassis around them all.
void assemble(const std::vector<Outcome>& parts, const LayoutGraph& g, bool around,
              DepthLayout& out) {
    const int base = around ? 1 : 0;
    out.l.assign(g.nodes, 0);
    out.h.assign(g.nodes, 0);
    int top = -1;
    for (const Outcome& o : parts) {
        const int lo = *std::min_element(o.solved.l.begin(), o.solved.l.end()) - base;
        for (int v = 0; v < o.problem.n; ++v) {
            out.l[o.problem.nodes[v]] = o.solved.l[v] - lo;
            out.h[o.problem.nodes[v]] = o.solved.h[v] - lo;
            top = std::max(top, o.solved.h[v] - lo);
        }
    }
    if (around) out.h[g.chassis] = top + 1;
    out.total = 0;
    for (int v = 0; v < g.nodes; ++v) out.total += out.h[v] - out.l[v] + 1;
}

int lower_bound_of(const std::vector<Outcome>& parts, bool around) {
    int bound = 0, layers = 0;
    for (const Outcome& o : parts) {
        bound += o.fell_back          ? o.problem.n
                 : o.solved.exhausted ? o.solved.total
                                      : chain_bound(o.problem);
        layers = std::max(layers, o.fell_back ? 1 : height_bound(o.problem));
    }
    return bound + (around ? layers + 2 : 0);
}

}  // namespace

std::string DepthLayout::status() const {
    if (fallback_components > 0) return "fallback";
    if (greedy) return "one layer per part";
    return optimal ? "optimal" : "best found";
}

DepthLayout solve_depths(const LayoutGraph& graph, const std::vector<std::string>& names,
                         const CspParams& params) {
    Stopwatch clock;
    DepthLayout out;
    out.feasible = true;
    if (graph.nodes == 0) {
        out.keeps_rules = out.optimal = true;
        return out;
    }
    const std::vector<Rule> rules = rules_of(graph, params);
    const bool around = chassis_apart(graph, rules, params);
    SolveStats stats;
    std::vector<Outcome> parts =
        solve_all(split(graph, rules, !params.split_components, around), params, clock, stats);
    bool exact = true;
    for (Outcome& o : parts) {
        exact = exact && o.solved.exhausted && o.solved.total >= 0;
        out.timed_out = out.timed_out || !o.solved.exhausted;
        if (o.solved.total >= 0) continue;
        if (clock.seconds() < params.seconds + params.explain_seconds)
            explain(o.problem, names, params.explain_seconds, !o.solved.exhausted, out);
        o.solved = fallback_layering(o.problem, names, out.dropped);
        o.fell_back = true;
        ++out.fallback_components;
    }
    if (around && exact && parts.size() > 0) {
        std::vector<Solved> solved;
        for (const Outcome& o : parts) solved.push_back(o.solved);
        std::vector<Problem> problems;
        for (const Outcome& o : parts) problems.push_back(o.problem);
        exact = trade_height(problems, solved, params.fails - stats.fails, clock, params.seconds,
                             stats);
        for (size_t i = 0; i < parts.size(); ++i) parts[i].solved = solved[i];
    }
    assemble(parts, graph, around, out);
    out.components = static_cast<int>(parts.size());
    out.keeps_rules = out.fallback_components == 0;
    out.greedy = !out.keeps_rules;
    out.optimal = exact && out.keeps_rules;
    out.lower_bound = out.optimal ? out.total : std::min(out.total, lower_bound_of(parts, around));
    out.solutions = stats.solutions;
    out.search_nodes = stats.nodes;
    out.improvements = stats.improvements;
    out.seconds = clock.seconds();
    return out;
}

}  // namespace fab::mechanism
