#include "slicer/infill_connect.h"

#include <algorithm>
#include <limits>
#include <numeric>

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
    for (size_t r = 0; r < area.size(); ++r) {
        std::vector<int> on;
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
    std::vector<int> parent(lines.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
        return x;
    };
    std::vector<int> link_of(ends.size(), -1);  // accepted link per end
    for (size_t k = 0; k < links.size(); ++k) {
        const Link& L = links[k];
        if (link_of[size_t(L.a)] >= 0 || link_of[size_t(L.b)] >= 0) continue;
        int ra = find(ends[size_t(L.a)].line), rb = find(ends[size_t(L.b)].line);
        if (ra == rb) continue;
        parent[size_t(ra)] = rb;
        link_of[size_t(L.a)] = link_of[size_t(L.b)] = int(k);
    }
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
