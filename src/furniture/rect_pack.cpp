#include "furniture/rect_pack.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "furniture/random.h"

namespace fab::furniture {

namespace {

using I = std::int64_t;

struct Footprint {
    I w = 0, h = 0;       // along x, along y (grid units)
    double rotation = 0;  // degrees
    Vec2 corner;          // the rotated shape's lower-left corner relative to its origin
};

struct Kind {
    int item = 0;  // index in inst.items
    std::vector<Footprint> footprints;
    int demand = 0;
};

struct Segment {
    I y0 = 0, len = 0, x = 0;  // the skyline: along y from y0, filled up to x
};

struct Placed {
    int kind = 0, footprint = 0;
    I x = 0, y = 0;
};

bool is_rectangle(const Path& p) {
    if (p.size() != 4) return false;
    for (size_t k = 0; k < 4; ++k) {
        const Vec2 a = p[k], b = p[(k + 1) % 4];
        if (a.x != b.x && a.y != b.y) return false;
    }
    return true;
}

bool whole(double v, double scale) {
    const double x = v * scale;
    return std::abs(x - std::round(x)) <= 1e-9 * std::max(1.0, std::abs(x));
}

double rect_scale(const NestInstance& inst) {
    for (double s = 1; s <= 1e6; s *= 10) {
        bool ok = whole(inst.strip_height, s);
        for (const NestItem& it : inst.items) {
            const Vec2 d = bounds(it.shape).size();
            ok = ok && whole(d.x, s) && whole(d.y, s);
        }
        if (ok) return s;
    }
    return 0;
}

class Search {
  public:
    Search(std::vector<Kind> kinds, I height, long budget)
        : kinds_(std::move(kinds)), height_(height), budget_(budget) {
        for (const Kind& k : kinds_) {
            total_ += k.demand;
            area_ += k.demand * k.footprints[0].w * k.footprints[0].h;
        }
    }
    I area() const { return area_; }
    void set_deadline(const Stopwatch* clock, double until) { clock_ = clock, until_ = until; }
    // A packing of every rectangle in [0, length] x [0, H], or false (none within the budget).
    // `seed` 0: the deterministic order (exact fits, then the tallest first); else exact fits
    // first, the others in a random order biased towards the tallest (a restart).
    bool run(I length, std::vector<Placed>& out, std::uint64_t seed = 0, long budget = -1) {
        length_ = length;
        nodes_ = 0;
        limit_ = budget >= 0 ? budget : budget_;
        rng_ = Rng(seed);
        randomised_ = seed != 0;
        slack_ = length * height_ - area_;
        if (slack_ < 0) return false;
        std::vector<int> left;
        for (const Kind& k : kinds_) left.push_back(k.demand);
        placed_.clear();
        if (!dfs({{0, height_, 0}}, left, 0)) return false;
        out = placed_;
        return true;
    }

    // The rest of a packing of `length` from a partial one (the skyline `sky` over the placed
    // rectangles `prefix`, `waste` left below it, `left` copies of each kind to place), or false.
    bool complete(I length, const std::vector<Segment>& sky, std::vector<int> left, I waste,
                  const std::vector<Placed>& prefix, long limit, std::vector<Placed>& out) {
        length_ = length;
        nodes_ = 0;
        limit_ = limit;
        randomised_ = false;
        slack_ = length * height_ - area_;
        if (waste > slack_) return false;
        placed_ = prefix;
        if (!dfs(sky, left, waste)) return false;
        out = placed_;
        return true;
    }
    static void merge(std::vector<Segment>& sky) {
        size_t n = 0;
        for (size_t i = 0; i < sky.size(); ++i) {
            if (sky[i].len <= 0) continue;
            if (n && sky[n - 1].x == sky[i].x)
                sky[n - 1].len += sky[i].len;
            else
                sky[n++] = sky[i];
        }
        sky.resize(n);
    }
    // Which sums 0..limit of the sides across `axis` (0: widths, 1: heights) the remaining
    // rectangles reach, each at most once and turned either way when allowed, as bits; empty
    // when `limit` is too many grid units for the table.
    std::vector<std::uint64_t> side_sums(const std::vector<int>& left, int axis, I limit) const {
        if (limit > 1000000) return {};
        const size_t words = size_t(limit) / 64 + 1;
        std::vector<std::uint64_t> can(words, 0), next(words);
        can[0] = 1;
        auto shifted_or = [&](const std::vector<std::uint64_t>& from, I by) {
            const size_t w = size_t(by) / 64, b = size_t(by) % 64;
            for (size_t i = words; i-- > w;) {
                std::uint64_t v = from[i - w] << b;
                if (b && i > w) v |= from[i - w - 1] >> (64 - b);
                next[i] |= v;
            }
        };
        for (size_t kind = 0; kind < kinds_.size(); ++kind)
            for (int c = 0; c < left[kind]; ++c) {
                next = can;
                for (const Footprint& fp : kinds_[kind].footprints)
                    if ((axis == 0 ? fp.w : fp.h) <= limit)
                        shifted_or(can, axis == 0 ? fp.w : fp.h);
                can.swap(next);
            }
        return can;
    }
    // The largest sum in `sums` up to r (r itself when `sums` is empty: no bound).
    static I reach_below(const std::vector<std::uint64_t>& sums, I r) {
        if (sums.empty()) return r;
        while (r > 0 && !((sums[size_t(r) / 64] >> (r % 64)) & 1)) --r;
        return r;
    }
    // Waste no placement can avoid: pits (lower than both sides) narrower than every remaining
    // rectangle or whose bottom no stack of them fills, and rows whose free length to the strip's
    // end no row of them fills (each horizontal line crosses distinct rectangles, so the part
    // of it they cover is a sum of their widths).
    I forced_waste(const std::vector<Segment>& sky, const std::vector<int>& left,
                   const std::vector<std::uint64_t>& heights,
                   const std::vector<std::uint64_t>& widths) const {
        I least_h = INT64_MAX, least_w = INT64_MAX;
        for (size_t kind = 0; kind < kinds_.size(); ++kind)
            if (left[kind])
                for (const Footprint& fp : kinds_[kind].footprints)
                    least_h = std::min(least_h, fp.h), least_w = std::min(least_w, fp.w);
        if (least_h == INT64_MAX) return 0;
        I waste = 0;
        for (size_t i = 0; i < sky.size(); ++i) {
            const I gap = length_ - sky[i].x;
            if (gap < least_w) {
                waste += gap * sky[i].len;
                continue;
            }
            I here = (gap - reach_below(widths, gap)) * sky[i].len;
            const I below = i > 0 ? sky[i - 1].x : length_,
                    above = i + 1 < sky.size() ? sky[i + 1].x : length_;
            if (below > sky[i].x && above > sky[i].x) {
                if (sky[i].len < least_h)
                    here = std::max(here, (std::min(below, above) - sky[i].x) * sky[i].len);
                else  // a unit wide at least
                    here = std::max(here, sky[i].len - reach_below(heights, sky[i].len));
            }
            waste += here;
        }
        return waste;
    }
    // Waste no placement can avoid, after Korf's wasted-space bound: the pieces' area, each unit
    // of which needs a row whose free length (to the strip's end) is at least the piece's least
    // extent along x, poured into the rows shortest first; likewise for the columns, whose free
    // runs (consecutive rows the skyline leaves open there) must be as long as a piece's least
    // extent along y. What no piece can reach is waste.
    I space_waste(const std::vector<Segment>& sky, const std::vector<int>& left) const {
        std::vector<std::pair<I, I>> need_x, need_y;  // (least extent, area)
        for (size_t kind = 0; kind < kinds_.size(); ++kind) {
            if (!left[kind]) continue;
            I mx = INT64_MAX, my = INT64_MAX;
            for (const Footprint& fp : kinds_[kind].footprints)
                mx = std::min(mx, fp.w), my = std::min(my, fp.h);
            const I a = left[kind] * kinds_[kind].footprints[0].w * kinds_[kind].footprints[0].h;
            need_x.push_back({mx, a});
            need_y.push_back({my, a});
        }
        std::vector<std::pair<I, I>> rows, columns;  // (free length, area)
        for (const Segment& s : sky)
            if (s.x < length_) rows.push_back({length_ - s.x, (length_ - s.x) * s.len});
        std::vector<I> levels;
        for (const Segment& s : sky)
            if (s.x < length_) levels.push_back(s.x);
        std::sort(levels.begin(), levels.end());
        levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
        for (size_t l = 0; l < levels.size(); ++l) {
            const I band = (l + 1 < levels.size() ? levels[l + 1] : length_) - levels[l];
            I run = 0;
            for (size_t i = 0; i <= sky.size(); ++i) {
                if (i < sky.size() && sky[i].x <= levels[l]) {
                    run += sky[i].len;
                    continue;
                }
                if (run) columns.push_back({run, run * band});
                run = 0;
            }
        }
        return std::max(poured_waste(rows, need_x), poured_waste(columns, need_y));
    }
    // Bins of a capacity (free length) and an area, pieces of a least extent and an area: the
    // bins' area no piece reaches when each piece may only go into bins at least its extent.
    static I poured_waste(std::vector<std::pair<I, I>>& bins, std::vector<std::pair<I, I>>& need) {
        std::sort(bins.begin(), bins.end());
        std::sort(need.begin(), need.end());
        I pool = 0, waste = 0;
        size_t p = 0;
        for (const auto& [capacity, area] : bins) {
            while (p < need.size() && need[p].first <= capacity) pool += need[p++].second;
            const I used = std::min(pool, area);
            pool -= used;
            waste += area - used;
        }
        return waste;
    }
    // The corner to fill: the bottom of the narrowest pit (a segment lower than both sides; in
    // any packing without waste a rectangle has its corner there, so every pit is as good a
    // choice, and the narrowest has the fewest rectangles that fit).
  public:
    static size_t lowest(const std::vector<Segment>& sky) {
        size_t k = sky.size();
        for (size_t i = 0; i < sky.size(); ++i) {
            const bool pit = (i == 0 || sky[i - 1].x > sky[i].x) &&
                             (i + 1 == sky.size() || sky[i + 1].x > sky[i].x);
            if (pit && (k == sky.size() || sky[i].len < sky[k].len)) k = i;
        }
        return k;
    }

  private:
    bool dfs(const std::vector<Segment>& sky, std::vector<int>& left, I waste) {
        if (int(placed_.size()) == total_) return true;
        if (++nodes_ > limit_) return false;
        if (nodes_ % 1024 == 0 && clock_ && clock_->seconds() >= until_) {
            nodes_ = limit_ + 1;  // the time is up: unwind
            return false;
        }
        const size_t k = lowest(sky);
        const Segment seg = sky[k];
        // Rectangles that fill the corner's height exactly first, then the taller ones.
        std::vector<std::pair<int, int>> options;
        for (size_t kind = 0; kind < kinds_.size(); ++kind) {
            if (!left[kind]) continue;
            for (size_t f = 0; f < kinds_[kind].footprints.size(); ++f) {
                const Footprint& fp = kinds_[kind].footprints[f];
                if (fp.h <= seg.len && seg.x + fp.w <= length_)
                    options.push_back({int(kind), int(f)});
            }
        }
        auto fp_of = [&](std::pair<int, int> o) -> const Footprint& {
            return kinds_[o.first].footprints[o.second];
        };
        // Restarts: first the rectangles flush with more of the corner's sides (its height, the
        // neighbour's edge or the strip's end), then the larger ones, with random weights.
        const I below = k > 0 ? sky[k - 1].x : -1, above = k + 1 < sky.size() ? sky[k + 1].x : -1;
        std::vector<double> key(options.size());
        std::vector<int> flush(options.size(), 0);
        for (size_t o = 0; o < options.size(); ++o) {
            const Footprint& fp = fp_of(options[o]);
            const I end = seg.x + fp.w;
            flush[o] = 2 * (fp.h == seg.len) + (end == below || end == above || end == length_);
            key[o] = randomised_ ? double(fp.w * fp.h) * (0.5 + rng_.uniform()) : double(fp.h);
        }
        std::vector<size_t> rank(options.size());
        for (size_t o = 0; o < rank.size(); ++o) rank[o] = o;
        std::stable_sort(rank.begin(), rank.end(), [&](size_t a, size_t b) {
            if (randomised_ && flush[a] != flush[b]) return flush[a] > flush[b];
            const bool ea = fp_of(options[a]).h == seg.len, eb = fp_of(options[b]).h == seg.len;
            return ea != eb ? ea : key[a] > key[b];
        });
        std::vector<std::pair<int, int>> sorted;
        for (size_t o : rank) sorted.push_back(options[o]);
        options = std::move(sorted);
        std::vector<std::pair<I, I>> tried;
        for (const auto& [kind, f] : options) {
            const Footprint& fp = fp_of({kind, f});
            if (std::find(tried.begin(), tried.end(), std::pair{fp.w, fp.h}) != tried.end())
                continue;  // an identical rectangle was tried here already
            tried.push_back({fp.w, fp.h});
            std::vector<Segment> next = sky;
            next[k] = {seg.y0, fp.h, seg.x + fp.w};
            next.insert(next.begin() + k + 1, Segment{seg.y0 + fp.h, seg.len - fp.h, seg.x});
            merge(next);
            --left[kind];
            placed_.push_back({kind, f, seg.x, seg.y0});
            if (waste + std::max(space_waste(next, left),
                                 forced_waste(next, left, side_sums(left, 1, height_),
                                              side_sums(left, 0, length_))) <=
                    slack_ &&
                dfs(next, left, waste))
                return true;
            placed_.pop_back();
            ++left[kind];
            if (nodes_ > limit_) return false;
        }
        // Give the corner up: fill it up to its lower neighbour (waste within the slack).
        I up = length_;
        if (k > 0) up = std::min(up, sky[k - 1].x);
        if (k + 1 < sky.size()) up = std::min(up, sky[k + 1].x);
        const I more = waste + (up - seg.x) * seg.len;
        if (up <= seg.x || more > slack_) return false;
        std::vector<Segment> next = sky;
        next[k].x = up;
        merge(next);
        return dfs(next, left, more);
    }

    std::vector<Kind> kinds_;
    I height_, length_ = 0, area_ = 0, slack_ = 0;
    long budget_, nodes_ = 0, limit_ = 0;
    const Stopwatch* clock_ = nullptr;
    double until_ = 1e300;
    Rng rng_{0};
    bool randomised_ = false;
    int total_ = 0;
    std::vector<Placed> placed_;
};

std::vector<Kind> rect_kinds(const NestInstance& inst, double scale) {
    std::vector<Kind> kinds;
    for (size_t k = 0; k < inst.items.size(); ++k) {
        const NestItem& it = inst.items[k];
        Kind kind{int(k), {}, it.demand};
        for (double r : it.orientations) {
            const Bounds2 b = bounds(placed_shape(inst, {it.id, r, {0, 0}}));
            const Footprint fp{I(std::llround(b.size().x * scale)),
                               I(std::llround(b.size().y * scale)), r, b.min};
            bool seen = false;
            for (const Footprint& g : kind.footprints) seen = seen || (g.w == fp.w && g.h == fp.h);
            if (!seen) kind.footprints.push_back(fp);
        }
        if (kind.demand > 0) kinds.push_back(std::move(kind));
    }
    std::stable_sort(kinds.begin(), kinds.end(), [](const Kind& a, const Kind& b) {
        return a.footprints[0].w * a.footprints[0].h > b.footprints[0].w * b.footprints[0].h;
    });
    return kinds;
}

// The skyline local search (after Wei, Oon, Zhu & Lim 2011): an order of the copies, and for
// each copy which way round it is tried first, is decoded into a packing of a given length by
// filling the lowest stretch of the skyline (odd chains: its narrowest pit), next to its taller
// side, with the first copy in the order that spans it exactly, else the first that fits (none: the
// stretch is raised to its lower neighbour, waste). The order is annealed to leave no area unplaced
// at lengths ever shorter; from time to time the last placements of the best order are undone and
// the depth-first search looks for a perfect completion (a large-neighbourhood repair).
struct Order {
    std::vector<int> copies;   // kind of each position
    std::vector<char> turned;  // per position: its footprints tried last first
};

struct Decoded {
    I unplaced = 0, waste = 0;
    std::vector<Segment> sky;
    std::vector<int> left;  // copies of each kind not placed
    std::vector<Placed> placed;
};

class Decoder {
  public:
    // `pits`: the narrowest pit is filled first rather than the lowest stretch.
    Decoder(const std::vector<Kind>& kinds, I height, bool pits)
        : kinds_(kinds), height_(height), pits_(pits) {}
    // The first `steps` placements of `order` in a strip of `length` (valid until the next call).
    const Decoded& operator()(const Order& order, I length, size_t steps = SIZE_MAX) const {
        Decoded& d = d_;
        d.unplaced = d.waste = 0;
        d.sky.assign(1, Segment{0, height_, 0});
        d.left.clear();
        for (const Kind& k : kinds_) d.left.push_back(k.demand);
        d.placed.clear();
        done_.assign(order.copies.size(), 0);
        while (d.placed.size() < std::min(steps, order.copies.size())) {
            size_t k = 0;
            if (pits_)
                k = Search::lowest(d.sky);
            else
                for (size_t i = 1; i < d.sky.size(); ++i)
                    if (d.sky[i].x < d.sky[k].x) k = i;
            const Segment seg = d.sky[k];
            if (seg.x >= length) break;
            const I below = k > 0 ? d.sky[k - 1].x : length,
                    above = k + 1 < d.sky.size() ? d.sky[k + 1].x : length;
            const auto [pos, f] = choose(order, seg, length);
            if (pos < 0) {
                d.waste += (std::min(below, above) - seg.x) * seg.len;
                d.sky[k].x = std::min(below, above);
                Search::merge(d.sky);
                continue;
            }
            const int kind = order.copies[size_t(pos)];
            const Footprint& fp = kinds_[size_t(kind)].footprints[size_t(f)];
            done_[size_t(pos)] = 1;
            --d.left[size_t(kind)];
            const bool low = below >= above;  // next to the taller side
            const I y = low ? seg.y0 : seg.y0 + seg.len - fp.h;
            d.placed.push_back({kind, f, seg.x, y});
            d.sky[k] = {seg.y0, seg.len - fp.h, seg.x};
            d.sky.insert(d.sky.begin() + long(k) + (low ? 0 : 1), Segment{y, fp.h, seg.x + fp.w});
            if (low) d.sky[k + 1].y0 = y + fp.h;
            Search::merge(d.sky);
        }
        for (size_t kind = 0; kind < kinds_.size(); ++kind)
            d.unplaced +=
                d.left[kind] * kinds_[kind].footprints[0].w * kinds_[kind].footprints[0].h;
        return d;
    }

  private:
    // (position in the order, footprint) of the copy to put on `seg`; position -1: none fits.
    std::pair<int, int> choose(const Order& order, const Segment& seg, I length) const {
        std::pair<int, int> first{-1, 0};
        for (size_t pos = 0; pos < order.copies.size(); ++pos) {
            if (done_[pos]) continue;
            const std::vector<Footprint>& fps = kinds_[size_t(order.copies[pos])].footprints;
            for (size_t t = 0; t < fps.size(); ++t) {
                const size_t f = order.turned[pos] ? fps.size() - 1 - t : t;
                if (fps[f].h > seg.len || seg.x + fps[f].w > length) continue;
                if (fps[f].h == seg.len) return {int(pos), int(f)};
                if (first.first < 0) first = {int(pos), int(f)};
            }
        }
        return first;
    }
    const std::vector<Kind>& kinds_;
    I height_;
    bool pits_;
    mutable std::vector<char> done_;
    mutable Decoded d_;
};

I packed_length(const std::vector<Kind>& kinds, const std::vector<Placed>& placed) {
    I length = 0;
    for (const Placed& p : placed)
        length = std::max(length, p.x + kinds[size_t(p.kind)].footprints[size_t(p.footprint)].w);
    return length;
}

struct SkylineParams {
    double until = 1e300;       // on `clock`
    long max_evaluations = -1;  // decodings (repeatable runs); -1: the time only
    long repair_every = 4000;   // decodings without a better order between repairs
    long repair_nodes = 3000;   // search nodes per repair
    double temperature = 0.03;  // of the mean copy area, falling linearly with the budget
    bool pits = false;          // decoding fills the narrowest pit first (else the lowest)
};

class SkylineSearch {
  public:
    SkylineSearch(const std::vector<Kind>& kinds, I height, I bound, const SkylineParams& params,
                  const Stopwatch& clock)
        : kinds_(kinds),
          height_(height),
          bound_(bound),
          params_(params),
          clock_(clock),
          decode_(kinds, height, params.pits),
          dfs_(kinds, height, 0) {
        for (size_t k = 0; k < kinds.size(); ++k)
            for (int c = 0; c < kinds[k].demand; ++c) {
                order_.copies.push_back(int(k));  // kinds come by decreasing area
                order_.turned.push_back(0);
                area_ += kinds[k].footprints[0].w * kinds[k].footprints[0].h;
            }
    }
    // The shortest packing found (empty: none).
    std::vector<Placed> run(Rng& rng, bool shuffled) {
        if (shuffled)
            for (size_t i = order_.copies.size(); i > 1; --i)
                std::swap(order_.copies[i - 1], order_.copies[size_t(rng.below(int(i)))]);
        I longest = 0;
        for (const Kind& k : kinds_)
            longest += k.demand * std::max(k.footprints[0].w, k.footprints[0].h);
        best_ = decode_(order_, longest).placed;
        for (I target = next_target(); target >= bound_ && !over(); target = next_target())
            if (!anneal(target, rng)) break;
        return best_;
    }

  private:
    I next_target() const {
        const I length = packed_length(kinds_, best_);
        return length - std::max<I>(1, length / 2000);
    }
    bool over() const {
        return (params_.max_evaluations >= 0 && evaluations_ >= params_.max_evaluations) ||
               clock_.seconds() >= params_.until;
    }
    double spent() const {
        if (params_.max_evaluations >= 0)
            return double(evaluations_) / double(std::max(1L, params_.max_evaluations));
        return std::min(1.0, clock_.seconds() / params_.until);
    }
    static void mutate(Order& m, Rng& rng) {
        const int n = int(m.copies.size());
        const size_t a = size_t(rng.below(n)), b = size_t(rng.below(n));
        switch (rng.below(3)) {
            case 0:
                std::swap(m.copies[a], m.copies[b]);
                std::swap(m.turned[a], m.turned[b]);
                break;
            case 1: {  // one copy moved elsewhere in the order
                const int c = m.copies[a];
                const char t = m.turned[a];
                m.copies.erase(m.copies.begin() + long(a));
                m.turned.erase(m.turned.begin() + long(a));
                m.copies.insert(m.copies.begin() + long(b), c);
                m.turned.insert(m.turned.begin() + long(b), t);
                break;
            }
            default:
                m.turned[a] ^= 1;
        }
    }
    // Anneals the order at `target` until a packing of it (or shorter) is found: true.
    bool anneal(I target, Rng& rng) {
        I current = decode_(order_, target).unplaced, least = current;
        Order best = order_, next;
        long since = 0;
        const double mean = double(area_) / double(order_.copies.size());
        while (!over()) {
            if (current == 0) return found(decode_(order_, target).placed);
            if (++since % params_.repair_every == 0 && repair(best, target)) return true;
            next = order_;  // keeps its storage
            mutate(next, rng);
            const I v = decode_(next, target).unplaced;
            ++evaluations_;
            const double t = params_.temperature * mean * (1 - spent()) + 1e-12;
            if (v <= current || rng.uniform() < std::exp(-double(v - current) / t)) {
                std::swap(order_, next);
                current = v;
                if (current < least) least = current, best = order_, since = 0;
            }
        }
        return false;
    }
    // The last placements of `order`'s packing undone, more and more of them, and the
    // depth-first search asked for a perfect completion within `target`.
    bool repair(const Order& order, I target) {
        const size_t n = order.copies.size();
        for (size_t undo = 4; undo <= n / 2 && !over(); undo += 3) {
            const Decoded d = decode_(order, target, n - undo);
            std::vector<Placed> out;
            evaluations_ += 1 + params_.repair_nodes / 100;  // in decodings' worth of work
            if (dfs_.complete(target, d.sky, d.left, d.waste, d.placed, params_.repair_nodes, out))
                return found(out);
        }
        return false;
    }
    bool found(std::vector<Placed> placed) {
        best_ = std::move(placed);
        return true;
    }

    const std::vector<Kind>& kinds_;
    I height_, bound_, area_ = 0;
    SkylineParams params_;
    const Stopwatch& clock_;
    Decoder decode_;
    Search dfs_;
    Order order_;
    std::vector<Placed> best_;
    long evaluations_ = 0;
};

}  // namespace

bool all_rectangles(const NestInstance& inst) {
    for (const NestItem& it : inst.items) {
        if (!is_rectangle(it.shape)) return false;
        for (double r : it.orientations)
            if (std::fmod(r, 90.0) != 0) return false;
    }
    return rect_scale(inst) > 0;
}

namespace {

NestResult to_result(const NestInstance& inst, const std::vector<Kind>& kinds, double scale,
                     const std::vector<Placed>& placed) {
    NestResult r;
    for (const Placed& p : placed) {
        const Kind& k = kinds[size_t(p.kind)];
        const Footprint& fp = k.footprints[size_t(p.footprint)];
        r.placements.push_back(
            {inst.items[size_t(k.item)].id,
             fp.rotation,
             {double(p.x) / scale - fp.corner.x, double(p.y) / scale - fp.corner.y}});
    }
    // Placements in the instance's copy order (items in order), as the other engines give.
    auto index = [&](int id) {
        for (size_t k = 0; k < inst.items.size(); ++k)
            if (inst.items[k].id == id) return k;
        return inst.items.size();
    };
    std::stable_sort(r.placements.begin(), r.placements.end(),
                     [&](const NestPlacement& a, const NestPlacement& b) {
                         return index(a.item) < index(b.item);
                     });
    for (const NestPlacement& p : r.placements)
        r.length = std::max(r.length, bounds(placed_shape(inst, p)).max.x);
    r.density = inst.item_area() / (r.length * inst.strip_height);
    return r;
}

// The depth-first search at lengths from the area bound up to `longest`: the first packing.
std::vector<Placed> search_lengths(const std::vector<Kind>& kinds, I height, I longest,
                                   const RectPackParams& params, const Stopwatch& sw) {
    Search search(kinds, height, params.nodes_per_length);
    search.set_deadline(&sw, params.seconds);
    const I bound = (search.area() + height - 1) / height;
    longest = std::max(bound, longest);
    std::vector<Placed> placed;
    for (I length = bound; length <= longest && sw.seconds() < params.seconds;
         length = std::max(length + 1, I(std::floor(double(length) * 1.002)))) {
        // The deterministic order first, then restarts in random orders (a depth-first search
        // stuck under a bad early choice rarely gets out of it within its budget).
        bool found = search.run(length, placed);
        for (int r = 0; r < params.restarts && !found && sw.seconds() < params.seconds; ++r)
            found = search.run(length, placed, derive_seed(std::uint64_t(length), std::uint64_t(r)),
                               params.restart_nodes);
        if (found) return placed;
    }
    return {};
}

// The skyline local search in `params.chains` independent chains; the shortest packing (the
// lowest chain among equals).
std::vector<Placed> search_skylines(const std::vector<Kind>& kinds, I height, I bound,
                                    const RectPackParams& params, const Stopwatch& sw) {
    const int chains = std::max(1, params.chains);
    std::vector<std::vector<Placed>> found(static_cast<size_t>(chains));
    SkylineParams sp;
    sp.until = params.skyline_evaluations >= 0 ? 1e300 : params.skyline_seconds;
    sp.max_evaluations = params.skyline_evaluations;
    tbb::parallel_for(0, chains, [&](int c) {
        Rng rng(derive_seed(params.seed, 2000 + std::uint64_t(c)));
        SkylineParams chain = sp;
        chain.pits = c % 2 == 1;  // a portfolio: neither way of filling is better throughout
        SkylineSearch search(kinds, height, bound, chain, sw);
        found[size_t(c)] = search.run(rng, c % 2 == 1);
    });
    std::vector<Placed> best;
    for (std::vector<Placed>& f : found)
        if (!f.empty() && (best.empty() || packed_length(kinds, f) < packed_length(kinds, best)))
            best = std::move(f);
    return best;
}

}  // namespace

std::optional<NestResult> pack_rectangles(const NestInstance& inst, const RectPackParams& params) {
    Stopwatch sw;
    if (!all_rectangles(inst)) return std::nullopt;
    const double scale = rect_scale(inst);
    const std::vector<Kind> kinds = rect_kinds(inst, scale);
    if (kinds.empty()) return std::nullopt;
    const I height = I(std::llround(inst.strip_height * scale));
    // Areas in grid units, and the strip's area at lengths up to all copies side by side, must
    // stay far inside 64 bits: beyond that (coordinates near 1e9 with fine fractions) no
    // rectangle search.
    double wide = 0, area_units = 0;
    for (const Kind& k : kinds) {
        wide += k.demand * double(std::max(k.footprints[0].w, k.footprints[0].h));
        area_units += k.demand * double(k.footprints[0].w) * double(k.footprints[0].h);
    }
    if (wide * double(height) > 1e17 || area_units > 1e17) return std::nullopt;
    I area = 0;
    for (const Kind& k : kinds) area += k.demand * k.footprints[0].w * k.footprints[0].h;
    const I bound = (area + height - 1) / height;
    const I longest =
        params.longest > 0 ? I(std::floor(params.longest * scale)) : bound + bound / 10;
    std::vector<Placed> best = search_lengths(kinds, height, longest, params, sw);
    const bool perfect = !best.empty() && packed_length(kinds, best) <= bound;
    if (!perfect && (params.skyline_seconds > 0 || params.skyline_evaluations >= 0)) {
        std::vector<Placed> sky = search_skylines(kinds, height, bound, params, sw);
        if (!sky.empty() &&
            (best.empty() || packed_length(kinds, sky) < packed_length(kinds, best)))
            best = std::move(sky);
    }
    if (best.empty()) return std::nullopt;
    NestResult r = to_result(inst, kinds, scale, best);
    r.seconds = sw.seconds();
    return r;
}

}  // namespace fab::furniture
