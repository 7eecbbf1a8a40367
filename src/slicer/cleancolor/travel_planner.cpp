// Thesis 1.4.4: constrained Dijkstra across all paths of a layer, backtracked to travel moves.
#include "slicer/cleancolor/travel_planner.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "slicer/cleancolor/printed_penalty.h"

namespace fab::cleancolor {

Path start_closed_at(const Path& ring, Vec2 near) {
    const size_t n = ring.size();
    if (n < 2) return ring;
    size_t best = 0;
    double best_d = 1e300, best_t = 0;
    for (size_t k = 0; k < n; ++k) {
        Vec2 a = ring[k], b = ring[(k + 1) % n], ab = b - a;
        double l2 = dot(ab, ab), t = l2 > 0 ? std::clamp(dot(near - a, ab) / l2, 0.0, 1.0) : 0;
        double d = distance(near, a + ab * t);
        if (d < best_d) best_d = d, best = k, best_t = t;
    }
    Vec2 a = ring[best], b = ring[(best + 1) % n];
    Vec2 q = a + (b - a) * best_t;
    Path out;
    out.push_back(q);
    for (size_t k = 1; k <= n; ++k) {
        Vec2 v = ring[(best + k) % n];
        if (distance(v, out.back()) > 1e-9) out.push_back(v);
    }
    if (out.size() > 1 && distance(out.back(), q) < 1e-9) out.pop_back();
    return out;
}

namespace {

// The entry point moved to the best corner (lowest seam cost) within `window` of it, if any.
Path snap_seam(const Stroke& st, const Paths& solid, Vec2 at, const PlannerParams& params) {
    const std::vector<double> c =
        seam_costs(st.points, material_on_left(st.points, solid), params.nav.seam_params);
    int best = -1;
    for (int k = 0; k < int(st.points.size()); ++k)
        if (distance(st.points[k], at) <= params.nav.seam_params.window + params.nav.resolution &&
            c[k] < 1.0 && (best < 0 || c[k] < c[best]))
            best = k;
    if (best < 0) return start_closed_at(st.points, at);
    Path out(st.points.begin() + best, st.points.end());
    out.insert(out.end(), st.points.begin(), st.points.begin() + best);
    return out;
}

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Phase {
    int log_begin = 0, log_end = 0;  // its (node, pred) in the log, settle order; pred -1 = source
    int entry = -1, exit = -1;       // open paths
};

// Min-heap of (cost, node) with four children per node: fewer levels than std::priority_queue's
// binary heap for the same pop order (the minimum pair, ties by node), so the same plans. A pair
// is kept as one 64-bit key, the cost's bits above the node's: costs are never negative, and the
// bits of non-negative floats order as the floats do, so comparing keys compares the pairs.
// A node is in it at most once: pushing a node already in lowers its key (pushes only ever
// lower a node's cost) instead of adding a stale pair that would be popped and skipped later;
// the valid pairs come out in the same order.
class QuadHeap {
  public:
    using Item = std::pair<float, int>;
    // pos: per node, its place in the heap, -1 (all -1 to start with, and left so by clear()).
    explicit QuadHeap(std::vector<int>& pos) : pos_(pos) {}
    bool empty() const { return v_.empty(); }
    void clear() {
        for (std::uint64_t x : v_) pos_[node(x)] = -1;
        v_.clear();
    }
    Item top() const {
        return {std::bit_cast<float>(std::uint32_t(v_.front() >> 32)), node(v_[0])};
    }
    void push(Item it) {
        const std::uint64_t x =
            std::uint64_t(std::bit_cast<std::uint32_t>(it.first)) << 32 | std::uint32_t(it.second);
        size_t k = pos_[it.second] >= 0 ? size_t(pos_[it.second]) : v_.size();
        if (k == v_.size()) v_.push_back(x);
        while (k > 0) {
            const size_t up = (k - 1) / 4;
            if (!(x < v_[up])) break;
            place(k, v_[up]);
            k = up;
        }
        place(k, x);
    }
    void pop() {
        pos_[node(v_.front())] = -1;
        const std::uint64_t x = v_.back();
        v_.pop_back();
        const size_t n = v_.size();
        if (n == 0) return;
        size_t k = 0;
        for (;;) {
            const size_t c0 = 4 * k + 1;
            if (c0 >= n) break;
            size_t best = c0;
            const size_t c1 = std::min(c0 + 4, n);
            for (size_t c = c0 + 1; c < c1; ++c)
                if (v_[c] < v_[best]) best = c;
            if (!(v_[best] < x)) break;
            place(k, v_[best]);
            k = best;
        }
        place(k, x);
    }

  private:
    static int node(std::uint64_t x) { return int(std::uint32_t(x)); }
    void place(size_t k, std::uint64_t x) {
        v_[k] = x;
        pos_[node(x)] = int(k);
    }
    std::vector<std::uint64_t> v_;
    std::vector<int>& pos_;
};

Path simplify_open(const Path& p, double tol) {
    if (p.size() <= 2) return p;
    return douglas_peucker(p, tol, false);
}

}  // namespace

std::vector<Move> plan_travel(const NavigationInput& in, Vec2 start, const PlannerParams& params,
                              const Bitmap* channel_mask, PlannerStats* stats, const Vec2* finish,
                              int finish_extruder, NavigationScratch* scratch,
                              const FreeOrder* fo_in) {
    std::vector<Move> out;
    std::vector<Vec2> off = in.offsets;
    if (off.empty()) off.push_back({0, 0});
    const int ne = int(off.size());
    NavigationScratch own;
    NavigationScratch& sc = scratch ? *scratch : own;
    const NavigationGraph g = navigation_graph(in, params.nav, &sc);
    const int n = g.size();
    const int paths = int(in.strokes.size());
    if (stats) stats->nodes = n, stats->edges = long(g.target.size());
    PrintedPenalty printed(g, in, params.nav);  // this layer's beads so far, per phase

    // Per-node state in the thread's buffers (no per-layer allocation).
    std::vector<NavigationScratch::PlannerNode>& node = sc.node;
    std::vector<NavigationScratch::Arc>& arcs = sc.arcs;
    std::vector<int>& touched = sc.touched;
    std::vector<std::pair<int, int>>& log = sc.log;  // every phase's settles, one after the other
    node.resize(n);
    for (int x = 0; x < n; ++x) node[x] = {kInf, -1, -1, g.stroke[x]};
    arcs.resize(g.target.size());
    for (size_t e = 0; e < arcs.size(); ++e) arcs[e] = {g.target[e], g.cost[e]};
    touched.clear();
    auto nearest_node = [&](Vec2 q) {  // the first node at the least distance()
        int best = 0;
        double best_d = distance(g.position(0), q);
        for (int k = 1; k < n; ++k) {
            const Vec2 v = g.position(k) - q;
            // distance() only where it can win: hypot is within an ulp of the root of this.
            const double lim = best_d * (1 + 1e-9);
            if (v.x * v.x + v.y * v.y > lim * lim) continue;
            const double d = distance(g.position(k), q);
            if (d < best_d) best_d = d, best = k;
        }
        return best;
    };
    // One phase per path, and a last one to `finish` when given. `order[p]` is the stroke that
    // phase p prints: p itself in the given order; with a free order, chosen by the search.
    const int phase_count = paths + (finish && n > 0 ? 1 : 0);
    std::vector<Phase> phases(phase_count);
    std::vector<int> order(paths);
    for (int k = 0; k < paths; ++k) order[k] = k;
    std::vector<int> children_left(paths, 0);
    std::vector<char> done(paths, 0), candidate(paths, 0);
    const FreeOrder* fo = nullptr;  // the order being searched (null: the given one)
    auto parent_of = [&](int k) {
        const int p = fo && k < int(fo->parent.size()) ? fo->parent[k] : -1;
        return p >= 0 && p < paths ? p : -1;
    };
    auto extruder_of = [&](int k) { return std::clamp(in.strokes[k].extruder, 0, ne - 1); };
    int active = -1;  // extruder of the last stroke printed
    // Free order: marks the strokes allowed next; returns the one to print without a search
    // (no graph node, or the only one allowed), else -1.
    auto choose_candidates = [&]() {
        std::fill(candidate.begin(), candidate.end(), 0);
        int count = 0, single = -1, empty = -1;
        for (int pass = 0; pass < 2 && count == 0; ++pass)
            for (int k = fo->fixed; k < paths; ++k)
                if (!done[k] && children_left[k] == 0 &&
                    (pass == 1 || !fo->group || active < 0 || extruder_of(k) == active)) {
                    candidate[k] = 1, ++count, single = k;
                    if (empty < 0 && g.stroke_nodes[k].empty()) empty = k;
                }
        if (count == 0)  // unreachable with a tree; any stroke left then
            for (int k = fo->fixed; k < paths && single < 0; ++k)
                if (!done[k]) single = k;
        return empty >= 0 ? empty : count <= 1 ? single : -1;
    };
    std::vector<std::pair<int, float>> sources;
    const int start_node = n > 0 ? nearest_node(start) : -1;
    const std::vector<int> finish_targets =
        finish && n > 0 ? std::vector<int>{nearest_node(*finish)} : std::vector<int>{};
    const std::vector<int> no_targets;
    sc.heap_pos.assign(n, -1);
    QuadHeap heap(sc.heap_pos);
    // One search through all phases in the order `use` allows; returns its total cost.
    auto search = [&](const FreeOrder* use) {
        fo = use;
        phases.assign(phase_count, Phase{});
        log.clear();
        for (int k = 0; k < paths; ++k) order[k] = k;
        std::fill(children_left.begin(), children_left.end(), 0);
        for (int k = 0; k < paths; ++k)
            if (parent_of(k) >= 0) ++children_left[parent_of(k)];
        std::fill(done.begin(), done.end(), 0);
        for (auto& nd : node) nd.settled_at = -1;
        active = -1;
        printed.clear();
        sources.clear();
        if (n > 0) sources.push_back({start_node, 0.f});
        for (int p = 0; p < phase_count && n > 0; ++p) {
            const bool is_finish = p == paths;
            int k = is_finish ? -1 : !fo || p < fo->fixed ? p : choose_candidates();
            const bool searching = !is_finish && k < 0;  // the first candidate settled decides
            const std::vector<int>* targets = &no_targets;
            bool cyclic = false;
            auto decide = [&](int stroke) {
                k = stroke;
                targets = &g.stroke_nodes[k];
                cyclic = in.strokes[k].closed && in.strokes[k].role != Role::Rampart &&
                         targets->size() > 1;
            };
            if (is_finish)
                targets = &finish_targets;
            else if (k >= 0)
                decide(k);
            auto is_target = [&](int x) {
                return is_finish ? x == (*targets)[0] : node[x].stroke == k;
            };
            for (int t : touched) node[t].dist = kInf, node[t].pred = -1;
            touched.clear();
            heap.clear();
            for (auto [s, c] : sources) {
                if (c < node[s].dist) {
                    if (node[s].dist == kInf) touched.push_back(s);
                    node[s].dist = c;
                    node[s].pred = -1;
                    heap.push({c, s});
                }
            }
            size_t remaining = searching ? 1 : targets->size();
            Phase& ph = phases[p];
            ph.log_begin = int(log.size());
            float bound =
                kInf;  // cyclic: entries costlier than the best + slack are not candidates
            while (!heap.empty() && remaining > 0) {
                auto [d, x] = heap.top();
                heap.pop();
                NavigationScratch::PlannerNode& nx = node[x];
                if (nx.settled_at == p || d > nx.dist) continue;
                if (d > bound) break;
                nx.settled_at = p;
                log.push_back({x, nx.pred});
                if (searching && k < 0 && nx.stroke >= 0 && candidate[nx.stroke]) {
                    decide(nx.stroke);
                    remaining = targets->size();
                }
                // (the finish phase too: it used to settle the whole graph)
                if ((k >= 0 || is_finish) && is_target(x)) {
                    if (remaining == targets->size())
                        bound = d + float(params.entry_slack_mm * params.nav.wd);
                    --remaining;
                    if (!cyclic) {
                        ph.entry = x;
                        break;
                    }
                }
                const bool inside = cyclic && nx.stroke == k;  // no arc along the cycle
                for (int e = g.first[x]; e < g.first[x + 1]; ++e) {
                    const int y = arcs[e].target;
                    NavigationScratch::PlannerNode& ny = node[y];
                    if (inside && ny.stroke == k) continue;
                    const float c =
                        d + arcs[e].cost + (printed.active() ? printed.extra(x, e) : 0.f);
                    if (c < ny.dist) {
                        if (ny.dist == kInf) touched.push_back(y);
                        ny.dist = c;
                        ny.pred = x;
                        heap.push({c, y});
                    }
                }
            }
            if (searching && k < 0) {  // no candidate reachable: the first one with nodes
                for (int s = 0; s < paths && k < 0; ++s)
                    if (candidate[s] && !g.stroke_nodes[s].empty()) decide(s);
                if (k < 0) decide(choose_candidates());
            }
            if (stats) stats->settled += long(log.size()) - ph.log_begin;
            std::vector<std::pair<int, float>> next;
            for (int t : *targets)
                if (node[t].settled_at == p) next.push_back({t, node[t].dist});
            if (next.empty() && !targets->empty()) {
                // Disconnected: jump straight from the cheapest source to the first target node.
                if (stats) ++stats->fallbacks;
                auto src = *std::min_element(sources.begin(), sources.end(),
                                             [](auto& a, auto& b) { return a.second < b.second; });
                int t = targets->front();
                log.push_back({src.first, -1});
                log.push_back({t, src.first});
                ph.entry = t;
                next.push_back({t, src.second + 1e6f});
            }
            if (!cyclic && ph.entry >= 0) {
                ph.exit = ph.entry;
                if (targets->size() == 2)
                    ph.exit = (*targets)[0] == ph.entry ? (*targets)[1] : (*targets)[0];
                const float at = node[ph.entry].dist;
                next = {{ph.exit, at == kInf ? next.front().second : at}};
            }
            ph.log_end = int(log.size());
            if (!next.empty()) sources = next;
            if (!is_finish) {
                order[p] = k;
                done[k] = 1;
                if (parent_of(k) >= 0) --children_left[parent_of(k)];
                active = extruder_of(k);
                printed.add(in.strokes[k]);
            }
        }

        float total = kInf;
        for (const auto& sc : sources) total = std::min(total, sc.second);
        return total;
    };
    if (fo_in && fo_in->both) {
        // Both orders on the same graph; the cheaper one is kept (the tree order on ties).
        const float tree_cost = search(nullptr);
        std::vector<Phase> tree_phases = std::move(phases);
        std::swap(log, sc.log_alt);
        std::vector<int> tree_order = order;
        auto tree_sources = sources;
        if (search(fo_in) >= tree_cost) {
            std::swap(log, sc.log_alt);
            phases = std::move(tree_phases);
            order = std::move(tree_order);
            sources = std::move(tree_sources);
        } else if (stats)
            ++stats->free_order_kept;
    } else
        search(fo_in);

    // Backtrack from the cheapest end.
    std::vector<int> entry(phase_count, -1);
    std::vector<std::vector<int>> chain(phase_count);
    int cur = -1;
    if (!sources.empty())
        cur = std::min_element(sources.begin(), sources.end(), [](auto& a, auto& b) {
                  return a.second < b.second;
              })->first;
    std::vector<int>& pred_of = sc.pred_of;  // one phase's predecessors at a time
    pred_of.assign(n, -2);
    for (int k = phase_count - 1; k >= 0 && cur >= 0; --k) {
        const Phase& ph = phases[k];
        const bool open_like = ph.exit >= 0;
        int x = open_like ? ph.entry : cur;
        if (x < 0) continue;
        for (int q = ph.log_begin; q < ph.log_end; ++q) pred_of[log[q].first] = log[q].second;
        entry[k] = x;
        std::vector<int>& c = chain[k];
        c.push_back(x);
        for (int guard = 0; guard < n + 1; ++guard) {
            int p = pred_of[x];
            if (p < 0) break;
            c.push_back(p);
            x = p;
        }
        for (int q = ph.log_begin; q < ph.log_end; ++q) pred_of[log[q].first] = -2;
        std::reverse(c.begin(), c.end());
        cur = c.front();
    }

    // Moves.
    Vec2 carriage = start;
    const double tol = params.nav.resolution * 0.5;
    for (int p = 0; p < paths; ++p) {
        const int k = order[p];
        const Stroke& st = in.strokes[k];
        if (st.points.empty()) continue;
        const int e = std::clamp(st.extruder, 0, ne - 1);
        Move pr;
        pr.travel = false;
        pr.extruder = e;
        pr.role = st.role;
        pr.width = st.width;
        pr.closed = st.closed;
        pr.source = k;
        pr.points = st.points;
        if (entry[p] >= 0) {
            Vec2 at = g.position(entry[p]) + off[e];
            if (st.closed && st.role != Role::Rampart) {
                pr.points = start_closed_at(st.points, at);
                if (params.nav.seam == SeamMode::Hidden)
                    pr.points = snap_seam(st, in.regions[e], at, params);
            } else if (!st.closed &&
                       distance(at, st.points.back()) < distance(at, st.points.front()))
                std::reverse(pr.points.begin(), pr.points.end());
        }
        Path travel{carriage};
        const std::vector<int>& c = chain[p];
        for (size_t v = 1; v + 1 < c.size(); ++v) travel.push_back(g.position(c[v]));
        travel.push_back(pr.points.front() - off[e]);
        travel = simplify_open(travel, tol);  // before the split: refills are sized on it
        std::vector<Move> pieces;
        if (params.refill && channel_mask &&
            params.layer_index >= params.refill_params.skip_layers) {
            pieces = split_refills(travel, e, *channel_mask, off, params.refill_params);
        } else {
            Move t;
            t.travel = true;
            t.extruder = e;
            t.points = travel;
            pieces.push_back(t);
        }
        for (Move& m : pieces) {
            // (refills keep every vertex: their volume was sized on this length)
            if (m.travel) m.points = simplify_open(m.points, tol);
            out.push_back(std::move(m));
        }
        carriage = (pr.closed ? pr.points.front() : pr.points.back()) - off[e];
        out.push_back(std::move(pr));
    }
    if (phase_count > paths) {
        Path travel{carriage};
        const std::vector<int>& c = chain[paths];
        for (size_t v = 1; v + 1 < c.size(); ++v) travel.push_back(g.position(c[v]));
        travel.push_back(*finish);
        Move t;
        t.travel = true;
        t.extruder = std::clamp(finish_extruder, 0, ne - 1);
        t.points = simplify_open(travel, tol);
        if (t.points.size() >= 2) out.push_back(std::move(t));
    }
    return out;
}

}  // namespace fab::cleancolor
