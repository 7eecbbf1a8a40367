#include "furniture/strip_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fab::furniture {

StripState shortened(const StripModel& m, const StripState& s, std::int64_t length,
                     std::int64_t split) {
    StripState out = s;
    const std::int64_t by = used_length(m, s) - length;
    for (size_t i = 0; i < s.pos.size(); ++i) {
        const IBox& b = m.shapes[s.shape[i]].box;
        if (s.pos[i].x + (b.x0 + b.x1) / 2 > split) out.pos[i].x -= by;
    }
    return out;
}

namespace {

std::int64_t draw_split(Rng& rng, std::int64_t length) {
    return std::int64_t(rng.uniform() * double(length));
}

// No layout is shorter than the widest copy (in its narrowest orientation) nor than the copies'
// area over the strip height: shortening below it can only fail, so the searches stop there.
std::int64_t least_length(const StripModel& m) {
    std::int64_t widest = 1;
    double area = 0;
    for (int c = 0; c < m.copies(); ++c) {
        std::int64_t narrowest = std::numeric_limits<std::int64_t>::max();
        for (int sh : m.shapes_of_kind[m.kind_of_copy[c]])
            narrowest = std::min(narrowest, m.shapes[sh].box.x1 - m.shapes[sh].box.x0);
        widest = std::max(widest, narrowest);
        area += m.copy_area[c] * m.scale * m.scale;
    }
    const double by_area = m.height > 0 ? std::floor(area / double(m.height)) : 0;
    return std::max(widest, std::int64_t(by_area));
}

// One separation attempt; a failure that did no move (nothing could be placed at all) is still
// counted, so a search on a move budget always ends.
// `cap` > 0 bounds the moves of this separation.
bool attempt(Separator& separator, StripState& s, std::int64_t length, Rng& rng,
             SearchBudget& budget, StripSearchStats& stats, StripSearchStats::Origin origin,
             long cap = 0) {
    const long before = budget.moves;
    SearchBudget bounded = budget;
    if (cap > 0)
        bounded.max_moves =
            budget.max_moves >= 0 ? std::min(budget.max_moves, before + cap) : before + cap;
    const bool ok = separator.separate(s, length, rng, bounded);
    budget.moves = bounded.moves;
    if (!ok && budget.moves == before) ++budget.moves;
    ++stats.tries[origin];
    stats.moves[origin] += budget.moves - before;
    return ok;
}

// A standard normal draw (Box-Muller on the repeatable generator).
double normal(Rng& rng) {
    const double u = 1 - rng.uniform(), v = rng.uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * v);
}

// Whether q lies strictly inside the ring (even-odd rule; a point on an edge counts as outside).
bool inside(const IRing& r, IPoint q) {
    bool in = false;
    for (size_t k = 0, j = r.size() - 1; k < r.size(); j = k++) {
        const IPoint a = r[j], b = r[k];
        if ((a.y > q.y) == (b.y > q.y)) continue;
        const double x = double(a.x) + double(q.y - a.y) * double(b.x - a.x) / double(b.y - a.y);
        if (double(q.x) < x) in = !in;
    }
    return in;
}

// A point inside the shape (relative to its reference): its area centroid, or its box centre,
// when inside; else its first vertex (on the boundary: the shape then never counts as covered).
IPoint inner_point(const StripShape& sh) {
    double a = 0, cx = 0, cy = 0;
    for (size_t k = 0, j = sh.ring.size() - 1; k < sh.ring.size(); j = k++) {
        const IPoint p = sh.ring[j], q = sh.ring[k];
        const double c = double(p.x) * double(q.y) - double(q.x) * double(p.y);
        a += c, cx += (double(p.x) + double(q.x)) * c, cy += (double(p.y) + double(q.y)) * c;
    }
    if (a != 0) {
        const IPoint c{std::llround(cx / (3 * a)), std::llround(cy / (3 * a))};
        if (inside(sh.ring, c)) return c;
    }
    const IPoint box{(sh.box.x0 + sh.box.x1) / 2, (sh.box.y0 + sh.box.y1) / 2};
    return inside(sh.ring, box) || sh.ring.empty() ? box : sh.ring.front();
}

// The copies other than `a` and `except` whose inner point lies inside copy a where it is
// (after sparrow's practically contained items).
std::vector<int> covered_by(const StripModel& m, const StripState& s, int a, int except) {
    const StripShape& sa = m.shapes[s.shape[a]];
    std::vector<int> out;
    for (int c = 0; c < m.copies(); ++c) {
        if (c == a || c == except) continue;
        const IPoint p = inner_point(m.shapes[s.shape[c]]);
        const IPoint q{s.pos[c].x + p.x - s.pos[a].x, s.pos[c].y + p.y - s.pos[a].y};
        if (q.x > sa.box.x0 && q.x < sa.box.x1 && q.y > sa.box.y0 && q.y < sa.box.y1 &&
            inside(sa.ring, q))
            out.push_back(c);
    }
    return out;
}

// Swaps the places of two large copies of different items (each keeps its orientation; the
// box centres trade places): a jump out of the basin the separator is stuck in.
void disrupt(const StripModel& m, StripState& s, double large_share, bool carry, Rng& rng) {
    const int n = m.copies();
    if (n < 2) return;
    std::vector<int> by_area(n);
    for (int i = 0; i < n; ++i) by_area[i] = i;
    std::stable_sort(by_area.begin(), by_area.end(),
                     [&](int a, int b) { return m.copy_area[a] > m.copy_area[b]; });
    double total = 0, sum = 0;
    for (int i = 0; i < n; ++i) total += m.copy_area[i];
    size_t large = 0;
    while (large < by_area.size() && sum < large_share * total)
        sum += m.copy_area[by_area[large++]];
    large = std::max<size_t>(large, 2);
    const int a = by_area[rng.below(int(large))];
    std::vector<int> others;
    for (size_t k = 0; k < large; ++k)
        if (m.kind_of_copy[by_area[k]] != m.kind_of_copy[a]) others.push_back(by_area[k]);
    if (others.empty())
        for (int i = 0; i < n; ++i)
            if (m.kind_of_copy[i] != m.kind_of_copy[a]) others.push_back(i);
    if (others.empty()) return;
    const int b = others[rng.below(int(others.size()))];
    auto centre = [&](int i) {
        const IBox& x = m.shapes[s.shape[i]].box;
        return IPoint{s.pos[i].x + (x.x0 + x.x1) / 2, s.pos[i].y + (x.y0 + x.y1) / 2};
    };
    const IPoint ca = centre(a), cb = centre(b);
    const IBox &ba = m.shapes[s.shape[a]].box, &bb = m.shapes[s.shape[b]].box;
    const IPoint pa = s.pos[a], pb = s.pos[b];
    s.pos[a] = {cb.x - (ba.x0 + ba.x1) / 2, cb.y - (ba.y0 + ba.y1) / 2};
    s.pos[b] = {ca.x - (bb.x0 + bb.x1) / 2, ca.y - (bb.y0 + bb.y1) / 2};
    // What each swapped copy now covers moves into the room it left: a large copy swapped with a
    // small one would otherwise sit on the small one's neighbours, which have nowhere to go.
    if (!carry) return;
    const std::vector<int> under_a = covered_by(m, s, a, b), under_b = covered_by(m, s, b, a);
    for (int c : under_a)
        s.pos[c] = {s.pos[c].x + pa.x - s.pos[a].x, s.pos[c].y + pa.y - s.pos[a].y};
    for (int c : under_b)
        s.pos[c] = {s.pos[c].x + pb.x - s.pos[b].x, s.pos[c].y + pb.y - s.pos[b].y};
}

struct Pooled {
    StripState state;
    double overlap = 0;
};

// Exploration (after sparrow's algorithm 12) until `until` of the budget is spent. The
// shortening starts at its largest and halves after each failure down to its least; only there
// do failed separations feed the pool that disruptions start from.
// Ends early, setting `stalled`, once `stall` (budget units) passed without a shorter layout.
StripState explore(const StripModel& m, Separator& separator, StripState best,
                   const StripSearchParams& p, Rng& rng, SearchBudget& budget, double start,
                   double until, double stall, double least_ratio, bool& stalled,
                   StripSearchStats& stats, const StripProgress& progress) {
    std::int64_t best_length = used_length(m, best);
    double last_gain = budget.position();
    stalled = false;
    std::vector<Pooled> pool;
    double ratio = p.explore_max;
    auto target_of = [&] {
        return std::min(best_length - 1, std::int64_t(double(best_length) * (1 - ratio)));
    };
    const std::int64_t least = least_length(m);
    std::int64_t target = target_of();
    StripState s = shortened(m, best, target, draw_split(rng, best_length));
    StripSearchStats::Origin origin = StripSearchStats::explore_from_best;
    while (!budget.over() && budget.fraction_used(start) < until && target >= least) {
        // A separation at the target is never longer than it (the separator counts a copy
        // beyond the end as a collision); the check keeps the best feasible state regardless.
        const long cap = origin == StripSearchStats::explore_disrupted ? p.disrupted_moves : 0;
        if (attempt(separator, s, target, rng, budget, stats, origin, cap) &&
            used_length(m, s) < best_length) {
            ++stats.successes[origin];
            origin = StripSearchStats::explore_from_best;
            best = s;
            best_length = used_length(m, best);
            last_gain = budget.position();
            if (progress) progress(best_length);
            pool.clear();
            target = target_of();
            s = shortened(m, best, target, draw_split(rng, best_length));
            continue;
        }
        if (budget.over()) break;
        if (budget.position() - last_gain >= stall) {
            stalled = true;
            break;
        }
        if (ratio > least_ratio) {
            ratio = std::max(least_ratio, 0.5 * ratio);
            target = target_of();
            s = shortened(m, best, target, draw_split(rng, best_length));
            continue;
        }
        const double o = separator.least_overlap();
        auto at = std::lower_bound(pool.begin(), pool.end(), o,
                                   [](const Pooled& a, double v) { return a.overlap < v; });
        pool.insert(at, {s, o});
        if (p.explore_fresh > 0 && rng.uniform() < p.explore_fresh) {
            s = shortened(m, best, target, draw_split(rng, best_length));
            origin = StripSearchStats::explore_from_best;
            continue;
        }
        const double pick = std::min(0.999, std::abs(normal(rng)) * p.pool_spread);
        s = pool[size_t(pick * double(pool.size()))].state;
        disrupt(m, s, p.large_share, p.carry_covered, rng);
        origin = StripSearchStats::explore_disrupted;
    }
    return best;
}

// Compression: shortenings from the best layout by a ratio falling linearly from the budget
// position `from` to `to`.
StripState compress(const StripModel& m, Separator& separator, StripState best,
                    const StripSearchParams& p, Rng& rng, SearchBudget& budget, double from,
                    double to, StripSearchStats& stats, const StripProgress& progress) {
    std::int64_t best_length = used_length(m, best);
    const std::int64_t least = least_length(m);
    while (!budget.over() && budget.position() < to) {
        const double f = budget.fraction_used(from, to);
        const double ratio = p.compress_max + (p.compress_min - p.compress_max) * f;
        const std::int64_t target =
            std::min(best_length - 1, std::int64_t(double(best_length) * (1 - ratio)));
        if (target < least) break;
        StripState s = shortened(m, best, target, draw_split(rng, best_length));
        if (attempt(separator, s, target, rng, budget, stats, StripSearchStats::compression) &&
            used_length(m, s) < best_length) {
            ++stats.successes[StripSearchStats::compression];
            best = std::move(s);
            best_length = used_length(m, best);
            if (progress) progress(best_length);
        }
    }
    return best;
}

// The exploration with its stall bursts, from budget position `start` to explore_share of what
// the budget had left there.
StripState explore_phase(const StripModel& m, Separator& separator, StripState best,
                         const StripSearchParams& params, Rng& rng, SearchBudget& budget,
                         StripSearchStats& st, const StripProgress& progress) {
    const double start = budget.position(), span = budget.end() - start;
    const double stall = params.explore_stall > 0 ? params.explore_stall * span
                                                  : std::numeric_limits<double>::infinity();
    double least_ratio = params.explore_min;
    for (bool stalled = true; stalled && !budget.over();) {
        best = explore(m, separator, std::move(best), params, rng, budget, start,
                       params.explore_share, stall, least_ratio, stalled, st, progress);
        if (!stalled) break;
        least_ratio = std::max(params.compress_min, least_ratio * params.stall_floor);
        // Not beyond the exploration's share: the final compression keeps its own.
        const double from = budget.position();
        const double to =
            std::min(from + params.stall_compress * span, start + params.explore_share * span);
        best = compress(m, separator, std::move(best), params, rng, budget, from, to, st, progress);
    }
    return best;
}

}  // namespace

StripState shrink_strip(const StripModel& m, StripState feasible, const StripSearchParams& params,
                        Rng& rng, SearchBudget& budget, const StripProgress& progress,
                        StripSearchStats* stats) {
    StripSearchStats own;
    StripSearchStats& st = stats ? *stats : own;
    Separator separator(m, params.separator);
    StripState best =
        explore_phase(m, separator, std::move(feasible), params, rng, budget, st, progress);
    return compress(m, separator, std::move(best), params, rng, budget, budget.position(),
                    budget.end(), st, progress);
}

StripState explore_strip(const StripModel& m, StripState feasible, const StripSearchParams& params,
                         Rng& rng, SearchBudget& budget, const StripProgress& progress,
                         StripSearchStats* stats) {
    StripSearchStats own;
    Separator separator(m, params.separator);
    return explore_phase(m, separator, std::move(feasible), params, rng, budget,
                         stats ? *stats : own, progress);
}

StripState compress_strip(const StripModel& m, StripState best, const StripSearchParams& params,
                          Rng& rng, SearchBudget& budget, const StripProgress& progress,
                          StripSearchStats* stats) {
    StripSearchStats own;
    Separator separator(m, params.separator);
    return compress(m, separator, std::move(best), params, rng, budget, budget.position(),
                    budget.end(), stats ? *stats : own, progress);
}

}  // namespace fab::furniture
