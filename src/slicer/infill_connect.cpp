#include "slicer/infill_connect.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

namespace fab::slicer {

namespace {

struct End {
    int line;   // index into lines
    bool back;  // the last point (else the first)
    int ring = -1;
    double s = 0;  // arc length along the ring
};

struct Link {
    double length;
    int a, b;  // indices into ends
    int ring;
    double sa, sb;  // going forward along the ring from sa to sb
};

// Nearest position on the rings: (ring, arc length, distance).
void locate(const Paths& rings, const std::vector<std::vector<double>>& cum, Vec2 p, int& ring,
            double& s, double& dist) {
    dist = std::numeric_limits<double>::max();
    for (size_t r = 0; r < rings.size(); ++r) {
        const Path& P = rings[r];
        for (size_t k = 0; k < P.size(); ++k) {
            Vec2 a = P[k], b = P[(k + 1) % P.size()];
            Vec2 d = b - a;
            double l2 = dot(d, d);
            double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
            double dd = distance(p, a + d * t);
            if (dd < dist) dist = dd, ring = int(r), s = cum[r][k] + t * std::sqrt(l2);
        }
    }
}

Path arc(const Path& ring, const std::vector<double>& cum, double from, double to) {
    // points of the ring strictly between arc lengths from -> to (forward, wrapping)
    Path out;
    double total = cum.back();
    double len = to >= from ? to - from : to + total - from;
    size_t n = ring.size();
    for (size_t k = 0; k < 2 * n; ++k) {
        size_t i = k % n;
        double s = cum[i] + (k >= n ? total : 0);
        double rel = s - from;
        if (rel <= 1e-9) continue;
        if (rel >= len - 1e-9) break;
        out.push_back(ring[i]);
    }
    return out;
}

// Which lines the links taken so far join into one chain (union-find over lines).
class JoinedLines {
  public:
    explicit JoinedLines(int lines) : parent_(static_cast<size_t>(lines)) {
        std::iota(parent_.begin(), parent_.end(), 0);
    }
    // Joins the chains of lines a and b; false (and nothing done) if they are one chain already.
    bool join(int a, int b) {
        const int ra = find(a), rb = find(b);
        if (ra == rb) return false;
        parent_[size_t(ra)] = rb;
        return true;
    }

  private:
    int find(int x) {
        while (parent_[size_t(x)] != x)
            x = parent_[size_t(x)] = parent_[size_t(parent_[size_t(x)])];
        return x;
    }
    std::vector<int> parent_;
};

// True if the links (per end, -1 none) leave every chain of lines a path: no link joins two
// lines already joined.
bool chains_acyclic(const std::vector<End>& ends, const std::vector<Link>& links,
                    const std::vector<int>& link_of, int lines) {
    JoinedLines joined(lines);
    for (size_t e = 0; e < ends.size(); ++e) {
        const int k = link_of[e];
        if (k < 0 || size_t(links[size_t(k)].a) != e) continue;  // each link once
        if (!joined.join(ends[size_t(links[size_t(k)].a)].line,
                         ends[size_t(links[size_t(k)].b)].line))
            return false;
    }
    return true;
}

// The shortest-first links leave chains whose free ends sit between linked ones: a piece of
// infill cut off by a hole ends with both its ends side by side on the hole (their link would
// close it into a loop), and every end around is taken. Along one ring, two free ends u and w
// with the ends between them linked in pairs, u | a1 a2 | ... | an-1 an | w, can take the other
// pairing, u a1 | a2 a3 | ... | an w: one link more, so one chain less (an augmenting path of the
// matching), when each new pair is a candidate link and the chains stay paths. One such flip
// alone may close a loop where two together do not (the two runs on either side of a cut-off
// piece), so pairs of runs on a ring are tried after single runs. Repeated until none is left.
struct Flip {
    std::vector<int> add, drop;  // links
};

// The runs of `on` (one ring, in order) from each free end to the next one that can flip.
std::vector<Flip> flippable_runs(const std::vector<int>& on, const std::vector<Link>& links,
                                 const std::vector<int>& forward, const std::vector<int>& link_of) {
    std::vector<Flip> runs;
    const size_t n = on.size();
    for (size_t i = 0; i < n && n >= 2; ++i) {
        if (link_of[size_t(on[i])] >= 0) continue;
        Flip f;
        bool found = false;
        for (size_t k = i; k < i + n; k += 2) {
            const int a = on[k % n], b = on[(k + 1) % n];
            const int lk = forward[size_t(a)];
            if (lk < 0 || links[size_t(lk)].b != b) break;
            f.add.push_back(lk);
            const int old = link_of[size_t(b)];
            if (old < 0) {
                found = b != on[i];
                break;
            }
            if (links[size_t(old)].a != b) break;  // b is linked backwards: not a pair
            f.drop.push_back(old);
        }
        if (found) runs.push_back(std::move(f));
    }
    return runs;
}

void augment_along_rings(const std::vector<End>& ends, const std::vector<Link>& links,
                         const std::vector<std::vector<int>>& on_ring, int lines,
                         std::vector<int>& link_of) {
    std::vector<int> forward(ends.size(), -1);  // candidate link to the next end along the ring
    for (size_t k = 0; k < links.size(); ++k) forward[size_t(links[k].a)] = int(k);
    // Each trial costs a pass over the ends: a budget of passes keeps a large solid area (a
    // thousand ends, tens of free ones) from taking a quadratic number of them.
    long budget = 4 * long(ends.size()) + 64;
    auto try_flips = [&](const Flip& f, const Flip* g) {
        --budget;
        std::vector<int> trial = link_of;
        for (const Flip* x : {&f, g})
            if (x) {
                for (int k : x->drop)
                    trial[size_t(links[size_t(k)].a)] = trial[size_t(links[size_t(k)].b)] = -1;
                for (int k : x->add)
                    trial[size_t(links[size_t(k)].a)] = trial[size_t(links[size_t(k)].b)] = k;
            }
        if (!chains_acyclic(ends, links, trial, lines)) return false;
        link_of = std::move(trial);
        return true;
    };
    // Runs lie between consecutive free ends, so two share an end only where one ends at the
    // free end the other starts from.
    auto share_an_end = [&](const Flip& f, const Flip& g) {
        return links[size_t(f.add.back())].b == links[size_t(g.add.front())].a ||
               links[size_t(g.add.back())].b == links[size_t(f.add.front())].a;
    };
    for (bool improved = true; improved && budget > 0;) {
        improved = false;
        for (const std::vector<int>& on : on_ring) {
            const std::vector<Flip> runs = flippable_runs(on, links, forward, link_of);
            for (size_t i = 0; i < runs.size() && !improved && budget > 0; ++i)
                improved = try_flips(runs[i], nullptr);
            for (size_t i = 0; i < runs.size() && !improved && budget > 0; ++i)
                for (size_t j = i + 1; j < runs.size() && !improved && budget > 0; ++j)
                    improved = !share_an_end(runs[i], runs[j]) && try_flips(runs[i], &runs[j]);
            if (improved) break;  // the runs of every ring changed: list them again
        }
    }
}

// Links taken shortest first in `order` (indices into links), each end once, no loop closed.
std::vector<int> greedy_links(const std::vector<End>& ends, const std::vector<Link>& links,
                              const std::vector<int>& order, int lines) {
    JoinedLines joined(lines);
    std::vector<int> link_of(ends.size(), -1);  // accepted link per end
    for (int k : order) {
        const Link& L = links[size_t(k)];
        if (link_of[size_t(L.a)] >= 0 || link_of[size_t(L.b)] >= 0) continue;
        if (!joined.join(ends[size_t(L.a)].line, ends[size_t(L.b)].line)) continue;
        link_of[size_t(L.a)] = link_of[size_t(L.b)] = k;
    }
    return link_of;
}

// The links that leave the fewest chains (then the least linking length): shortest first, then
// augmented; and again from orders where each length is stretched by up to half at random (the
// shortest-first choice is only a heuristic of the longest linear forest, which is hard), with a
// fixed seed so that slicing stays repeatable.
std::vector<int> best_links(const std::vector<End>& ends, const std::vector<Link>& links,
                            const std::vector<std::vector<int>>& on_ring, int lines) {
    constexpr int kTries = 24;
    std::vector<int> order(links.size());
    std::iota(order.begin(), order.end(), 0);  // links are sorted by length
    std::vector<int> best;
    size_t best_count = 0;
    double best_len = 0;
    std::mt19937 rng(12345);
    std::vector<double> key(links.size());
    // Up to 5 orders in a row without a better result after the last better one.
    for (int t = 0, last_better = 0; t < kTries && t - last_better <= 5; ++t) {
        if (t > 0) {
            for (size_t k = 0; k < links.size(); ++k)
                key[k] = links[k].length * (1 + 0.5 * double(rng() >> 8) / double(1 << 24));
            std::iota(order.begin(), order.end(), 0);
            std::stable_sort(order.begin(), order.end(),
                             [&](int x, int y) { return key[size_t(x)] < key[size_t(y)]; });
        }
        std::vector<int> link_of = greedy_links(ends, links, order, lines);
        augment_along_rings(ends, links, on_ring, lines, link_of);
        size_t count = 0;
        double len = 0;
        for (size_t e = 0; e < ends.size(); ++e)
            if (link_of[e] >= 0 && size_t(links[size_t(link_of[e])].a) == e)
                ++count, len += links[size_t(link_of[e])].length;
        if (t == 0 || count > best_count || (count == best_count && len < best_len - 1e-9))
            best = std::move(link_of), best_count = count, best_len = len, last_better = t;
        if (2 * best_count + 2 >= ends.size()) break;  // one chain: nothing better
    }
    return best;
}

}  // namespace

Paths connect_along_boundary(const Paths& lines, const Paths& area, double max_link,
                             double on_boundary) {
    if (lines.size() < 2) return lines;
    std::vector<std::vector<double>> cum(area.size());
    for (size_t r = 0; r < area.size(); ++r) {
        cum[r].assign(area[r].size() + 1, 0);
        for (size_t k = 0; k < area[r].size(); ++k)
            cum[r][k + 1] = cum[r][k] + distance(area[r][k], area[r][(k + 1) % area[r].size()]);
    }
    std::vector<End> ends;
    for (size_t l = 0; l < lines.size(); ++l)
        for (bool back : {false, true}) {
            End e{int(l), back};
            double d;
            locate(area, cum, back ? lines[l].back() : lines[l].front(), e.ring, e.s, d);
            if (d > on_boundary) e.ring = -1;
            ends.push_back(e);
        }
    // neighbours along each ring
    std::vector<Link> links;
    std::vector<std::vector<int>> on_ring(area.size());  // ends on each ring, in ring order
    for (size_t r = 0; r < area.size(); ++r) {
        std::vector<int>& on = on_ring[r];
        for (size_t k = 0; k < ends.size(); ++k)
            if (ends[k].ring == int(r)) on.push_back(int(k));
        std::sort(on.begin(), on.end(),
                  [&](int a, int b) { return ends[size_t(a)].s < ends[size_t(b)].s; });
        double total = cum[r].back();
        for (size_t k = 0; k < on.size() && on.size() >= 2; ++k) {
            int a = on[k], b = on[(k + 1) % on.size()];
            if (ends[size_t(a)].line == ends[size_t(b)].line) continue;
            double sa = ends[size_t(a)].s, sb = ends[size_t(b)].s;
            double len = sb >= sa ? sb - sa : sb + total - sa;
            if (len <= max_link) links.push_back({len, a, b, int(r), sa, sb});
        }
    }
    std::stable_sort(links.begin(), links.end(),
                     [](const Link& x, const Link& y) { return x.length < y.length; });
    std::vector<int> link_of = best_links(ends, links, on_ring, int(lines.size()));
    // walk the chains from lines with a free end
    Paths out;
    std::vector<char> used(lines.size(), 0);
    auto end_index = [](int line, bool back) { return size_t(2 * line + (back ? 1 : 0)); };
    for (size_t start = 0; start < lines.size(); ++start) {
        if (used[start]) continue;
        bool free_front = link_of[end_index(int(start), false)] < 0;
        bool free_back = link_of[end_index(int(start), true)] < 0;
        if (!free_front && !free_back) continue;  // middle of a chain: reached from an end
        Path chain;
        int line = int(start);
        bool enter_back = !free_front;  // enter at the free end
        while (true) {
            used[size_t(line)] = 1;
            const Path& P = lines[size_t(line)];
            if (enter_back)
                chain.insert(chain.end(), P.rbegin(), P.rend());
            else
                chain.insert(chain.end(), P.begin(), P.end());
            size_t exit = end_index(line, !enter_back);
            int lk = link_of[exit];
            if (lk < 0) break;
            const Link& L = links[size_t(lk)];
            size_t other = size_t(L.a) == exit ? size_t(L.b) : size_t(L.a);
            const Path& ring = area[size_t(L.ring)];
            Path via = arc(ring, cum[size_t(L.ring)], L.sa, L.sb);
            if (size_t(L.a) != exit) std::reverse(via.begin(), via.end());
            chain.insert(chain.end(), via.begin(), via.end());
            line = ends[other].line;
            enter_back = ends[other].back;
            if (used[size_t(line)]) break;
        }
        out.push_back(std::move(chain));
    }
    for (size_t l = 0; l < lines.size(); ++l)
        if (!used[l]) out.push_back(lines[l]);
    return out;
}

}  // namespace fab::slicer
