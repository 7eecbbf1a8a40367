#include "furniture/rect_pack.h"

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

  private:
    static void merge(std::vector<Segment>& sky) {
        std::vector<Segment> m;
        for (const Segment& s : sky) {
            if (s.len <= 0) continue;
            if (!m.empty() && m.back().x == s.x)
                m.back().len += s.len;
            else
                m.push_back(s);
        }
        sky = std::move(m);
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
    // The corner to fill: the bottom of the narrowest pit (a segment lower than both sides; in
    // any packing without waste a rectangle has its corner there, so every pit is as good a
    // choice, and the narrowest has the fewest rectangles that fit).
    static size_t lowest(const std::vector<Segment>& sky) {
        size_t k = sky.size();
        for (size_t i = 0; i < sky.size(); ++i) {
            const bool pit = (i == 0 || sky[i - 1].x > sky[i].x) &&
                             (i + 1 == sky.size() || sky[i + 1].x > sky[i].x);
            if (pit && (k == sky.size() || sky[i].len < sky[k].len)) k = i;
        }
        return k;
    }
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
            if (waste + forced_waste(next, left, side_sums(left, 1, height_),
                                     side_sums(left, 0, length_)) <=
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

}  // namespace

bool all_rectangles(const NestInstance& inst) {
    for (const NestItem& it : inst.items) {
        if (!is_rectangle(it.shape)) return false;
        for (double r : it.orientations)
            if (std::fmod(r, 90.0) != 0) return false;
    }
    return rect_scale(inst) > 0;
}

std::optional<NestResult> pack_rectangles(const NestInstance& inst, const RectPackParams& params) {
    Stopwatch sw;
    if (!all_rectangles(inst)) return std::nullopt;
    const double scale = rect_scale(inst);
    const std::vector<Kind> kinds = rect_kinds(inst, scale);
    if (kinds.empty()) return std::nullopt;
    const I height = I(std::llround(inst.strip_height * scale));
    Search search(kinds, height, params.nodes_per_length);
    search.set_deadline(&sw, params.seconds);
    const I bound = (search.area() + height - 1) / height;
    const I longest = params.longest > 0 ? std::max(bound, I(std::floor(params.longest * scale)))
                                         : bound + bound / 10;
    std::vector<Placed> placed;
    for (I length = bound; length <= longest && sw.seconds() < params.seconds;
         length = std::max(length + 1, I(std::floor(double(length) * 1.002)))) {
        // The deterministic order first, then restarts in random orders (a depth-first search
        // stuck under a bad early choice rarely gets out of it within its budget).
        bool found = search.run(length, placed);
        for (int r = 0; r < params.restarts && !found && sw.seconds() < params.seconds; ++r)
            found = search.run(length, placed, derive_seed(std::uint64_t(length), std::uint64_t(r)),
                               params.restart_nodes);
        if (!found) continue;
        NestResult r;
        std::vector<NestPlacement> by_kind;
        for (const Placed& p : placed) {
            const Kind& k = kinds[p.kind];
            const Footprint& fp = k.footprints[p.footprint];
            r.placements.push_back(
                {inst.items[k.item].id,
                 fp.rotation,
                 {double(p.x) / scale - fp.corner.x, double(p.y) / scale - fp.corner.y}});
        }
        // Placements in the instance's copy order (items in order), as the other engines give.
        std::stable_sort(r.placements.begin(), r.placements.end(),
                         [&](const NestPlacement& a, const NestPlacement& b) {
                             auto index = [&](int id) {
                                 for (size_t k = 0; k < inst.items.size(); ++k)
                                     if (inst.items[k].id == id) return k;
                                 return inst.items.size();
                             };
                             return index(a.item) < index(b.item);
                         });
        for (const NestPlacement& p : r.placements)
            r.length = std::max(r.length, bounds(placed_shape(inst, p)).max.x);
        r.density = inst.item_area() / (r.length * inst.strip_height);
        r.seconds = sw.seconds();
        return r;
    }
    return std::nullopt;
}

}  // namespace fab::furniture
