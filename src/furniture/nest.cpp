#include "furniture/nest.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <set>

#include "core/checked.h"
#include "core/error.h"
#include "core/progress.h"
#include "furniture/compaction.h"
#include "furniture/docking.h"
#include "furniture/exact_slide.h"
#include "furniture/orderings.h"
#include "furniture/rect_pack.h"
#include "furniture/strip_search.h"

namespace fab::furniture {

double NestInstance::item_area() const {
    double a = 0;
    for (const NestItem& it : items) a += it.demand * std::abs(signed_area(it.shape));
    return a;
}

namespace {

// Documented limits of an instance (issue 19, row 4): every copy gets its own rasters and the
// strip is as long as all copies side by side, so 100 000 copies or 5 000 shapes spend the whole
// time budget (and gigabytes) before the first docking. The benchmarks hold at most 99 copies.
constexpr long kMaxCopies = 10000;
constexpr long kMaxShapeOrientations = 2000;  // distinct (item, orientation) rasters
constexpr size_t kMaxVertices = 100000;       // per polygon

void check_instance_size(const NestInstance& inst, const std::string& file) {
    long copies = 0, kinds = 0;
    for (const NestItem& it : inst.items) {
        copies += it.demand;
        kinds += long(it.orientations.size());
    }
    if (copies > kMaxCopies)
        throw InputError(file, std::to_string(copies) + " copies to place, at most " +
                                   std::to_string(kMaxCopies));
    if (kinds > kMaxShapeOrientations)
        throw InputError(file, std::to_string(kinds) + " item orientations to rasterise, at most " +
                                   std::to_string(kMaxShapeOrientations));
}

}  // namespace

NestInstance parse_nest_instance(const Json& j, const std::string& file) {
    NestInstance inst;
    if (!j.is_object())
        throw InputError(file, "expected a JSON object with 'strip_height' and 'items'");
    inst.name = get_string_or(j, "name", "", "", file);
    inst.strip_height = get_number(j, "strip_height", "", file);
    if (!(inst.strip_height > 0)) throw InputError(file, "'strip_height' must be positive");
    if (!j.contains("items") || !j["items"].is_array() || j["items"].empty())
        throw InputError(file, "'items' must be a non-empty array");
    int index = 0;
    std::set<int> ids;
    for (const Json& ji : j["items"]) {
        std::string where = "items[" + std::to_string(index++) + "]";
        NestItem it;
        it.id = int(checked(get_number(ji, "id", where, file), {-1e9, 1e9}, where + ".id", file));
        if (!ids.insert(it.id).second)
            throw InputError(file, where + ".id: " + std::to_string(it.id) +
                                       " is the id of an earlier item too (ids must be distinct)");
        it.demand = int(get_number_or(ji, "demand", 1, where, file));
        if (it.demand < 0 || it.demand > 100000) throw InputError(file, where + ": bad 'demand'");
        if (ji.contains("allowed_orientations")) {
            if (!ji["allowed_orientations"].is_array())
                throw InputError(file,
                                 where + ".allowed_orientations: expected an array of degrees");
            for (const Json& o : ji["allowed_orientations"]) {
                if (!o.is_number())
                    throw InputError(file, where + ".allowed_orientations: expected numbers");
                it.orientations.push_back(checked(o.get<double>(), {-360, 360},
                                                  where + ".allowed_orientations (degrees)", file));
            }
        }
        if (it.orientations.empty()) it.orientations = {0.0};
        const Json* data =
            ji.contains("shape") && ji["shape"].is_object() && ji["shape"].contains("data")
                ? &ji["shape"]["data"]
                : nullptr;
        if (!data || !data->is_array())
            throw InputError(file, where + ".shape.data: expected a polygon");
        if (data->size() > kMaxVertices)
            throw InputError(file, where + ".shape.data: " + std::to_string(data->size()) +
                                       " vertices, at most " + std::to_string(kMaxVertices));
        for (const Json& p : *data) {
            if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
                throw InputError(file, where + ".shape.data: expected [x, y] pairs");
            const Vec2 v{p[0].get<double>(), p[1].get<double>()};
            if (!(std::abs(v.x) <= kMaxCoordinateMm && std::abs(v.y) <= kMaxCoordinateMm))
                throw InputError(file, where + ".shape.data: coordinate out of range (|v| <= 1e9)");
            it.shape.push_back(v);
        }
        if (it.shape.size() > 1 && it.shape.front() == it.shape.back()) it.shape.pop_back();
        if (it.shape.size() < 3 || std::abs(signed_area(it.shape)) <= 0)
            throw InputError(file, where + ".shape.data: degenerate polygon");
        if (long e = self_crossing_edge(it.shape); e >= 0)
            throw InputError(file, where + ".shape.data: self-intersecting polygon (edge " +
                                       std::to_string(e) + ")");
        if (signed_area(it.shape) < 0) it.shape = reversed(it.shape);
        inst.items.push_back(std::move(it));
    }
    check_instance_size(inst, file);
    return inst;
}

NestInstance read_nest_instance(const std::string& path) {
    return parse_nest_instance(read_json_file(path), path);
}

Path placed_shape(const NestInstance& inst, const NestPlacement& p) {
    for (const NestItem& it : inst.items)
        if (it.id == p.item) {
            Path r;
            double a = deg2rad(p.rotation), c = std::cos(a), s = std::sin(a);
            if (std::fmod(p.rotation, 90.0) == 0) {  // exact quarter turns
                int q = ((int(p.rotation / 90.0) % 4) + 4) % 4;
                c = q == 0 ? 1 : q == 2 ? -1 : 0;
                s = q == 1 ? 1 : q == 3 ? -1 : 0;
            }
            for (Vec2 v : it.shape)
                r.push_back(Vec2{c * v.x - s * v.y, s * v.x + c * v.y} + p.translation);
            return r;
        }
    return {};
}

namespace {

// Raster scale: enough rows that the smallest item spans a dozen pixels, within [80, 240] (a
// coarser raster docks faster: more of the order search in the time budget). When
// every coordinate is an integer, the pixel is snapped to a unit fraction 1/k (or a whole number
// of units) so that vertices and axis-parallel edges fall on pixel borders: conservative
// rasterisation then loses nothing along them.
double auto_pixel(const NestInstance& inst, int rows) {
    const double H = inst.strip_height;
    if (rows > 0) return H / rows;
    double smallest = 1e300;
    bool integral = true;
    for (const NestItem& it : inst.items) {
        Bounds2 b = bounds(it.shape);
        smallest = std::min(smallest, std::min(b.size().x, b.size().y));
        for (Vec2 v : it.shape)
            integral = integral && v.x == std::round(v.x) && v.y == std::round(v.y);
    }
    const int target = std::clamp(int(std::ceil(12.0 * H / smallest)), 80, 240);
    if (!integral) return H / target;
    double best = H / target, best_gap = 1e300;
    auto offer = [&](double pixel) {
        const double r = std::floor(H / pixel + 1e-9);
        if (r < 64 || r > 260) return;
        if (std::abs(r - target) < best_gap) best = pixel, best_gap = std::abs(r - target);
    };
    for (int k = 1; k <= 64; ++k) offer(1.0 / k);
    for (int m = 2; m <= 100000 && H / m >= 100; ++m) offer(m);
    return best;
}

struct Chain {
    std::vector<int> order;
    Layout layout;
    Layout compacted;  // the shortest compaction of the layouts found best along the way
    long dockings = 0;
};

}  // namespace

namespace {

// The copies as rasters (one per copy, in instance order) at the chosen scale.
struct RasterCopies {
    double pixel = 0;
    int rows = 0;
    std::vector<PartRasters> parts;
    std::vector<int> kind_of;
    long width = 0;  // the copies side by side, each in its widest orientation
};

RasterCopies raster_copies(const NestInstance& inst, const NestParams& params) {
    RasterCopies rc;
    rc.pixel = params.pixel > 0 ? params.pixel : auto_pixel(inst, params.rows);
    rc.rows = int(std::floor(inst.strip_height / rc.pixel + 1e-9));
    std::vector<PartRasters> kinds;
    for (const NestItem& it : inst.items)
        kinds.push_back(rasterize_orientations({it.shape}, rc.pixel, it.orientations));
    for (size_t k = 0; k < inst.items.size(); ++k)
        for (int d = 0; d < inst.items[k].demand; ++d) {
            rc.parts.push_back(kinds[k]);
            rc.kind_of.push_back(int(k));
            int m = 0;
            for (const RasterPart& r : kinds[k].orientations) m = std::max(m, std::max(r.w, r.h));
            rc.width += m;
        }
    if (rc.parts.empty()) throw InputError("", "the instance has no item to place");
    if (rc.rows < 8 || rc.rows > 4000)
        throw InputError("", "the raster scale gives " + std::to_string(rc.rows) +
                                 " rows across the strip (8..4000)");
    for (size_t k = 0; k < kinds.size(); ++k) {
        bool fits = false;
        for (const RasterPart& r : kinds[k].orientations) fits = fits || r.h <= rc.rows;
        if (!fits)
            throw InputError("", "item " + std::to_string(inst.items[k].id) +
                                     " is taller than the strip in every allowed orientation");
    }
    return rc;
}

DockingParams strip_docking_params(const NestParams& params) {
    DockingParams dp;
    dp.fixed_height = true;
    dp.prefer_left = true;
    dp.stride = 1;
    dp.settle = params.settle;
    dp.settle_chosen = params.settle_chosen;
    dp.left_before_e = params.criterion == 1;
    if (params.criterion == 2) dp.e_sides = 1;
    return dp;
}

// The board only needs to hold layouts a few times longer than the first one (smaller
// height-fields and occupancy to copy along the incremental docking).
Board trimmed_board(const RasterCopies& rc, const std::vector<int>& start,
                    const DockingParams& dp) {
    std::vector<Board> boards{{int(rc.width) + 1, rc.rows}};
    const Layout first = dock(rc.parts, start, boards, dp);
    int longest = 0;
    for (const PartRasters& p : rc.parts)
        for (const RasterPart& r : p.orientations) longest = std::max(longest, r.w);
    if (first.ok) boards[0].w = std::min(boards[0].w, 3 * first.used[0].w + longest + 1);
    return boards[0];
}

// A neighbouring order: two copies swapped, or one moved elsewhere (within `reach` places).
// Returns the first position whose item changes (n when the layout cannot change).
int neighbour_order(std::vector<int>& order, const std::vector<int>& cur,
                    const std::vector<int>& kind_of, int reach, Rng& rng) {
    const int n = int(order.size());
    int a = rng.below(n), b = rng.below(n - 1);
    if (b >= a) ++b;
    if (reach > 0 && std::abs(b - a) > reach) {  // a nearby position
        b = std::clamp(a + rng.below(2 * reach + 1) - reach, 0, n - 1);
        if (b == a) b = a + 1 < n ? a + 1 : a - 1;
    }
    if (rng.below(2) == 0) {
        std::swap(order[a], order[b]);
    } else {  // move one part elsewhere in the order
        int v = order[a];
        order.erase(order.begin() + a);
        order.insert(order.begin() + b, v);
    }
    // Copies of one item are interchangeable: the layout changes from the first position
    // whose item differs.
    int same = std::min(a, b);
    const int last = std::max(a, b);
    while (same <= last && kind_of[order[same]] == kind_of[cur[same]]) ++same;
    return same > last ? n : same;
}

// Shorter, or as short and more compact (parts further left): a gentler landscape than the
// length alone, whose plateaus are wide.
bool no_worse(const Layout& a, const Layout& b) {
    double w = a.wastage(), wb = b.wastage();
    return w < wb - 1e-12 || (w <= wb + 1e-12 && a.profile_area <= b.profile_area);
}

// Annealing acceptance of a longer layout, the temperature falling linearly with the budget.
bool accept_longer(const Layout& l, const Layout& cur, const NestParams& params, long dockings,
                   double seconds_used, double search_seconds, Rng& rng) {
    if (!(params.temperature > 0)) return false;
    const double done = params.max_dockings >= 0 ? double(dockings) / params.max_dockings
                                                 : seconds_used / search_seconds;
    const double t = params.temperature * std::max(0.0, 1.0 - done);
    const double d = double(l.used[0].w - cur.used[0].w) / cur.used[0].w;
    return t > 0 && rng.uniform() < std::exp(-std::max(d, 1e-4) / t);
}

struct ChainSetup {
    const RasterCopies& rc;
    const Board& board;
    const DockingParams& dp;
    const std::vector<int>& start;
    const NestParams& params;
    double search_seconds;
    const Stopwatch& sw;
};

// One chain of the order search (thesis 2.2.3.2): an annealing walk over docking orders;
// `on_best` is called with each new best layout.
template <class OnBest>
Chain run_chain(const ChainSetup& cs, int c, OnBest on_best) {
    const NestParams& params = cs.params;
    Rng rng(derive_seed(params.seed, c));
    IncrementalDocking docking(cs.rc.parts, cs.board, cs.dp);
    Chain ch;  // the best found
    // Chains start from the decreasing-area order (a random order starts far worse on many
    // copies) or, every other one with `shuffle_odd_chains`, from a random order (diversity
    // on few parts); chains differ by their random moves.
    ch.order = cs.start;
    if (params.shuffle_odd_chains && c % 2 == 1) shuffle(ch.order, rng);
    ch.layout = docking.dock(ch.order, 0);
    docking.accept();
    ch.dockings = 1;
    Chain cur = ch;  // the annealing walk
    const int n = int(cs.rc.parts.size());
    std::vector<int> order;
    int idle = 0;
    while ((params.max_dockings < 0 || ch.dockings < params.max_dockings) &&
           (params.max_dockings >= 0 || cs.sw.seconds() < cs.search_seconds) && n > 1) {
        order = cur.order;
        const int same = neighbour_order(order, cur.order, cs.rc.kind_of, params.reach, rng);
        if (same == n) {
            if (++idle > 10000) break;  // every copy alike: no move changes the layout
            continue;
        }
        idle = 0;
        Layout l = docking.dock(order, same);
        ++ch.dockings;
        if (!l.ok) continue;
        if (!no_worse(l, cur.layout) && !accept_longer(l, cur.layout, params, ch.dockings,
                                                       cs.sw.seconds(), cs.search_seconds, rng))
            continue;
        docking.accept();
        cur.order = order;
        cur.layout = std::move(l);
        if (!no_worse(cur.layout, ch.layout)) continue;
        const bool shorter = cur.layout.used[0].w < ch.layout.used[0].w;
        ch.order = cur.order;
        ch.layout = cur.layout;
        if (params.compact && shorter) {
            Layout cl = ch.layout;
            compact_strip(cl, cs.rc.parts, cs.board);
            if (!ch.compacted.ok || cl.used[0].w < ch.compacted.used[0].w)
                ch.compacted = std::move(cl);
        }
        on_best(ch.layout);
    }
    return ch;
}

// The least wasteful chain's layout, compacted, or a shorter compaction found along the way.
Layout best_of_chains(const std::vector<Chain>& results, const RasterCopies& rc, const Board& board,
                      bool compact) {
    size_t best = 0;
    for (size_t c = 1; c < results.size(); ++c)
        if (results[c].layout.wastage() < results[best].layout.wastage() - 1e-12) best = c;
    Layout l = results[best].layout;
    if (compact) {
        compact_strip(l, rc.parts, board);
        for (const Chain& ch : results)
            if (ch.compacted.ok && ch.compacted.used[0].w < l.used[0].w) l = ch.compacted;
    }
    return l;
}

NestResult result_of_layout(const NestInstance& inst, const RasterCopies& rc, const Layout& l) {
    NestResult result;
    result.pixel = rc.pixel;
    double length = 0;
    for (size_t k = 0; k < rc.parts.size(); ++k) {
        const Placement& p = l.parts[k];
        const RasterPart& r = rc.parts[k].orientations[p.orientation];
        NestPlacement np;
        np.item = inst.items[rc.kind_of[k]].id;
        np.rotation = r.rotation_deg;
        np.translation = placement_translation(r, rc.pixel, p.x, p.y);
        result.placements.push_back(np);
        length = std::max(length, bounds(placed_shape(inst, np)).max.x);
    }
    result.length = length;
    result.density = inst.item_area() / (length * inst.strip_height);
    return result;
}

// `give_up_after` (seconds, infinite: never): a docking still running then is abandoned, and
// with no layout docked the result has no placements (for a caller that has another layout).
NestResult nest_raster(const NestInstance& inst, const NestParams& params,
                       const NestProgress& progress, double give_up_after) {
    Stopwatch sw;
    const RasterCopies rc = raster_copies(inst, params);
    DockingParams dp = strip_docking_params(params);
    if (std::isfinite(give_up_after))
        dp.give_up = [&sw, give_up_after] { return sw.seconds() > give_up_after; };
    // Start from decreasing area (a classic first-fit order), then explore swaps.
    std::vector<int> start = identity_order(int(rc.parts.size()));
    std::stable_sort(start.begin(), start.end(),
                     [&](int a, int b) { return rc.parts[a].area > rc.parts[b].area; });
    const Board board = trimmed_board(rc, start, dp);
    // The exact slide at the end gets the last 5 % of the time.
    const double search_seconds = params.exact ? 0.95 * params.seconds : params.seconds;
    const int chains = std::max(1, params.chains);
    std::vector<Chain> results(chains);
    std::mutex mutex;
    double best_density = 0;
    const double area = inst.item_area();
    const ChainSetup cs{rc, board, dp, start, params, search_seconds, sw};
    tbb::parallel_for(0, chains, [&](int c) {
        results[c] = run_chain(cs, c, [&](const Layout& best) {
            if (!progress) return;
            std::lock_guard<std::mutex> lock(mutex);
            double dens = area / (best.used[0].w * rc.pixel * inst.strip_height);
            if (dens > best_density) best_density = dens;
            progress(sw.seconds(), best_density);
        });
    });
    if (std::none_of(results.begin(), results.end(),
                     [](const Chain& ch) { return ch.layout.ok; })) {
        NestResult none;
        none.length = std::numeric_limits<double>::infinity();
        none.seconds = sw.seconds();
        return none;
    }
    NestResult result =
        result_of_layout(inst, rc, best_of_chains(results, rc, board, params.compact));
    for (const Chain& ch : results) result.dockings += ch.dockings;
    if (params.exact) {
        ExactSlideParams sp;
        if (params.max_dockings < 0) sp.seconds = std::max(0.0, params.seconds - sw.seconds());
        slide_exact(inst, result, sp);
    }
    result.seconds = sw.seconds();
    return result;
}

// The docking with a spacing: on the parts grown by half of it (mitred corners reach beyond
// the round offset, so the real parts end up at least the spacing apart); the length and
// density are those of the real parts.
NestResult nest_raster_spaced(const NestInstance& inst, const NestParams& params,
                              const NestProgress& progress,
                              double give_up_after = std::numeric_limits<double>::infinity()) {
    if (!(params.spacing > 0)) return nest_raster(inst, params, progress, give_up_after);
    NestInstance grown = inst;
    for (NestItem& it : grown.items) {
        // Two grid steps of the booleans more: their rounding never brings parts closer.
        Paths g =
            offset({it.shape}, 0.5 * params.spacing + 2 / kClipperScale, JoinType::Miter, 2.0);
        size_t k = 0;
        for (size_t i = 1; i < g.size(); ++i)
            if (std::abs(signed_area(g[i])) > std::abs(signed_area(g[k]))) k = i;
        if (!g.empty()) it.shape = is_ccw(g[k]) ? g[k] : reversed(g[k]);
    }
    NestResult r = nest_raster(grown, params, progress, give_up_after);
    if (r.placements.empty()) return r;
    r.length = 0;
    for (const NestPlacement& p : r.placements)
        r.length = std::max(r.length, bounds(placed_shape(inst, p)).max.x);
    r.density = inst.item_area() / (r.length * inst.strip_height);
    return r;
}

// Rectangles: first a search for a packing without waste at the area bound (a proven optimum),
// then lengths up from it for a twentieth of the time, then the skyline local search up to 80 %
// of the time. Bounded by work only in repeatable runs.
std::optional<NestResult> rectangle_stage(const NestInstance& inst, const NestParams& params,
                                          const NestProgress& progress) {
    RectPackParams rect;
    rect.seconds = 0.05 * params.seconds;
    rect.skyline_seconds = 0.8 * params.seconds;
    rect.chains = std::max(1, params.chains);
    rect.seed = params.seed;
    if (params.max_dockings >= 0) {  // the area bound only: budgets in nodes and decodings
        rect.longest = 1e-300;
        rect.seconds = 1e300;
        rect.skyline_evaluations = std::max(0L, params.max_moves);
    }
    return pack_rectangles(inst, rect, progress);
}

// The overlap searches (strip_search.h) from the docking's layout, `params.chains` of them in
// parallel, each with its own moves: first every chain separates the start and explores; then,
// with `share_best`, every chain compresses the shortest explored layout (the lowest chain on
// ties), else its own. The shortest feasible state found, or nothing when no chain separated.
std::optional<StripState> overlap_chains(const StripModel& model, StripState start,
                                         const NestInstance& inst, const NestParams& params,
                                         const Stopwatch& sw, long max_moves, bool repeatable,
                                         double start_density, const NestProgress& progress) {
    const int chains = std::max(1, params.chains);
    std::vector<StripState> found(chains);
    std::vector<char> ok(chains, 0);
    std::vector<Rng> rngs;
    for (int c = 0; c < chains; ++c) rngs.emplace_back(derive_seed(params.seed, 1000 + c));
    // What follows the searches (the best state back to placements) takes a few hundredths.
    const double until = repeatable ? 1e300 : 0.995 * params.seconds - 0.05;
    std::vector<SearchBudget> budgets(chains, SearchBudget{&sw, until, max_moves, 0});
    std::mutex mutex;
    double best_density = start_density;
    const double total_area = inst.item_area();
    const StripProgress report = [&](std::int64_t length) {
        if (!progress) return;
        std::lock_guard<std::mutex> lock(mutex);
        const double d = total_area * model.scale / (double(length) * inst.strip_height);
        best_density = std::max(best_density, d);
        progress(sw.seconds(), best_density);
    };
    const StripSearchParams sp;
    tbb::parallel_for(0, chains, [&](int c) {
        StripState s = start;
        // The raster layout, rounded to the grid and with the spacing the raster ignores,
        // may overlap: separated at its length, or a few percent longer.
        Separator first(model, sp.separator);
        std::int64_t length = used_length(model, s);
        bool separated = false;
        for (int k = 0; k < 6 && !separated && !budgets[c].over(); ++k, length += length / 25)
            separated = first.separate(s, length, rngs[c], budgets[c]);
        if (!separated) return;
        found[c] = params.share_best
                       ? explore_strip(model, std::move(s), sp, rngs[c], budgets[c], report)
                       : shrink_strip(model, std::move(s), sp, rngs[c], budgets[c], report);
        ok[c] = 1;
    });
    // The chain of the shortest state, `incumbent` kept on ties (-1: none yet).
    auto shortest_from = [&](int incumbent) {
        for (int c = 0; c < chains; ++c)
            if (ok[c] && (incumbent < 0 || used_length(model, found[c]) <
                                               used_length(model, found[size_t(incumbent)])))
                incumbent = c;
        return incumbent;
    };
    int shortest = shortest_from(-1);
    if (shortest < 0) return std::nullopt;
    if (!params.share_best) return found[size_t(shortest)];
    const StripState explored = found[size_t(shortest)];
    tbb::parallel_for(0, chains, [&](int c) {
        if (ok[c]) found[c] = compress_strip(model, explored, sp, rngs[c], budgets[c], report);
    });
    return found[size_t(shortest_from(shortest))];
}

}  // namespace

NestResult nest(const NestInstance& inst, const NestParams& params, const NestProgress& progress) {
    Stopwatch sw;
    if (!params.overlap_search) return nest_raster_spaced(inst, params, progress);
    const bool repeatable = params.max_dockings >= 0;
    // Rectangles first (a packing without waste ends the run); the general search below starts
    // from the shorter of their layout and the docking's.
    std::optional<NestResult> rects;
    if (!(params.spacing > 0) && all_rectangles(inst)) {
        rects = rectangle_stage(inst, params, progress);
        if (rects && rects->density >= 1 - 1e-12) {
            rects->seconds = sw.seconds();
            return *rects;
        }
    }
    NestParams rp = params;
    rp.seconds = params.seconds * params.raster_share;
    rp.exact = false;
    // With the rectangles' layout in hand, the docking (one pass over very many copies can take
    // longer than the whole budget) is abandoned at the end of the time.
    const double give_up = rects && !repeatable ? 0.995 * params.seconds - sw.seconds()
                                                : std::numeric_limits<double>::infinity();
    NestResult raster = nest_raster_spaced(inst, rp, progress, give_up);
    if (rects && rects->length < raster.length) raster = *rects;
    const long max_moves = repeatable ? std::max(0L, params.max_moves) : params.max_moves;
    if (max_moves == 0) {
        raster.seconds = sw.seconds();
        return raster;
    }
    // The search keeps n x n pair tables and a no-fit polygon slot per pair of shapes: beyond
    // these sizes (far beyond the benchmarks) the docking's layout is the answer.
    size_t copies = 0, shapes = 0;
    for (const NestItem& it : inst.items) copies += it.demand, shapes += it.orientations.size();
    if (copies > 2000 || shapes > 800) {
        raster.seconds = sw.seconds();
        return raster;
    }
    const StripModel model = build_strip_model(inst, params.spacing);
    StripState start;
    if (!state_from_result(model, inst, raster, start)) return raster;
    NestResult best = raster;
    if (std::optional<StripState> s =
            overlap_chains(model, std::move(start), inst, params, sw, max_moves, repeatable,
                           raster.density, progress)) {
        NestResult r = result_from_state(model, inst, *s);
        if (r.length < best.length) best = std::move(r);
    }
    best.pixel = raster.pixel;
    best.dockings = raster.dockings;
    best.seconds = sw.seconds();
    return best;
}

NestCheck validate_nest(const NestInstance& inst, const NestResult& r, double tol, double spacing) {
    NestCheck check;
    std::vector<Path> shapes;
    std::vector<Bounds2> boxes;
    const double eps = 1e-9 * std::max(inst.strip_height, r.length);
    for (const NestPlacement& p : r.placements) {
        const NestItem* item = nullptr;
        for (const NestItem& it : inst.items)
            if (it.id == p.item) item = &it;
        if (!item) {
            ++check.wrong_count;
            shapes.push_back({});
            boxes.push_back({});
            continue;
        }
        bool allowed = false;
        for (double o : item->orientations) allowed = allowed || std::abs(o - p.rotation) < 1e-9;
        if (!allowed) ++check.bad_orientation;
        shapes.push_back(placed_shape(inst, p));
        Bounds2 b = bounds(shapes.back());
        boxes.push_back(b);
        if (b.min.x < -eps || b.min.y < -eps || b.max.x > r.length + eps ||
            b.max.y > inst.strip_height + eps)
            ++check.outside;
    }
    for (const NestItem& it : inst.items) {
        int n = 0;
        for (const NestPlacement& p : r.placements) n += p.item == it.id;
        if (n != it.demand) ++check.wrong_count;
    }
    for (size_t a = 0; a < shapes.size(); ++a)
        for (size_t b = a + 1; b < shapes.size(); ++b) {
            if (boxes[a].empty() || boxes[b].empty()) continue;
            if (boxes[a].max.x + spacing <= boxes[b].min.x ||
                boxes[b].max.x + spacing <= boxes[a].min.x ||
                boxes[a].max.y + spacing <= boxes[b].min.y ||
                boxes[b].max.y + spacing <= boxes[a].min.y)
                continue;
            // With a spacing, the parts grown by half of it (round joins, whose chords stay
            // inside the true offset) must not overlap.
            const Paths pa = spacing > 0 ? offset({shapes[a]}, 0.5 * spacing, JoinType::Round, 3.0,
                                                  1e-3 * spacing)
                                         : Paths{shapes[a]};
            const Paths pb = spacing > 0 ? offset({shapes[b]}, 0.5 * spacing, JoinType::Round, 3.0,
                                                  1e-3 * spacing)
                                         : Paths{shapes[b]};
            double overlap = std::abs(area(intersection(pa, pb)));
            check.max_overlap_area = std::max(check.max_overlap_area, overlap);
            if (overlap >
                tol * std::min(std::abs(signed_area(shapes[a])), std::abs(signed_area(shapes[b]))))
                ++check.overlapping_pairs;
        }
    return check;
}

Json nest_to_json(const NestResult& r) {
    Json j;
    j["length"] = r.length;
    j["density"] = r.density;
    Json arr = Json::array();
    for (const NestPlacement& p : r.placements)
        arr.push_back({{"item", p.item},
                       {"rotation", p.rotation},
                       {"translation", {p.translation.x, p.translation.y}}});
    j["placements"] = arr;
    return j;
}

NestResult nest_from_json(const Json& j, const NestInstance& inst, const std::string& file) {
    NestResult r;
    r.length = get_number(j, "length", "", file);
    r.density = get_number_or(j, "density", 0, "", file);
    if (!j.contains("placements") || !j["placements"].is_array())
        throw InputError(file, "'placements' must be an array");
    int k = 0;
    for (const Json& p : j["placements"]) {
        std::string where = "placements[" + std::to_string(k++) + "]";
        NestPlacement np;
        np.item = int(get_number(p, "item", where, file));
        np.rotation = get_number(p, "rotation", where, file);
        if (!p.contains("translation") || !p["translation"].is_array() ||
            p["translation"].size() != 2)
            throw InputError(file, where + ".translation: expected [x, y]");
        np.translation = {p["translation"][0].get<double>(), p["translation"][1].get<double>()};
        r.placements.push_back(np);
    }
    (void)inst;
    return r;
}

std::string nest_svg(const NestInstance& inst, const NestResult& r) {
    const double H = inst.strip_height, L = std::max(r.length, 1e-9);
    const double scale = 1000.0 / std::max(L, H);
    char buf[256];
    std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.1f\" height=\"%.1f\" "
                  "viewBox=\"0 0 %.6g %.6g\">\n",
                  L * scale, H * scale, L, H);
    s += buf;
    std::snprintf(buf, sizeof buf, "<g transform=\"translate(0 %.6g) scale(1 -1)\">\n", H);
    s += buf;
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"0\" y=\"0\" width=\"%.6g\" height=\"%.6g\" fill=\"#f4f4f4\" "
                  "stroke=\"#000\" stroke-width=\"%.4g\"/>\n",
                  L, H, H / 400);
    s += buf;
    for (const NestPlacement& p : r.placements) {
        Path shape = placed_shape(inst, p);
        std::string d;
        for (size_t k = 0; k < shape.size(); ++k) {
            std::snprintf(buf, sizeof buf, "%s%.6g %.6g ", k ? "L" : "M", shape[k].x, shape[k].y);
            d += buf;
        }
        int hue = (p.item * 67) % 360;
        std::snprintf(
            buf, sizeof buf,
            "<path d=\"%sZ\" fill=\"hsl(%d,60%%,70%%)\" stroke=\"#333\" stroke-width=\"%.4g\"/>\n",
            d.c_str(), hue, H / 800);
        s += buf;
    }
    s += "</g>\n</svg>\n";
    return s;
}

}  // namespace fab::furniture
