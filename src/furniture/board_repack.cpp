#include "furniture/board_repack.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/progress.h"
#include "furniture/random.h"
#include "furniture/strip_search.h"

namespace fab::furniture {

namespace {

// The outer ring of a part's packed outline (counter-clockwise): what may not overlap.
Path packed_outer(const Paths& outline, double kerf) {
    const Paths cut = cut_paths(outline, kerf);
    size_t k = 0;
    for (size_t i = 1; i < cut.size(); ++i)
        if (std::abs(signed_area(cut[i])) > std::abs(signed_area(cut[k]))) k = i;
    return is_ccw(cut[k]) ? cut[k] : reversed(cut[k]);
}

// Exact quarter turns (no rounding drift on axis-parallel edges).
Vec2 quarter_turned(Vec2 v, int quarters) {
    for (int k = 0; k < (quarters & 3); ++k) v = {-v.y, v.x};
    return v;
}

Paths transformed(const Paths& p, int quarters, Vec2 shift) {
    Paths r = p;
    for (Path& ring : r)
        for (Vec2& v : ring) v = quarter_turned(v, quarters) + shift;
    return r;
}

// One packing of a board's parts: each part turned by `quarters` then shifted.
struct BoardPacking {
    std::vector<int> quarters;
    std::vector<Vec2> shift;
};

// A board's parts as a strip-packing instance in a frame turned by `turn` quarters (1: the
// strip runs along the board's y), each item its packed outline from its box corner, placed
// where it lies now.
struct BoardStrip {
    int turn = 0;
    NestInstance inst;
    NestResult start;
    std::vector<Vec2> corner;  // per item: what its shape was shifted by
};

BoardStrip board_strip(const std::vector<PlacedPart>& placed, const std::vector<int>& on_board,
                       int turn, const RepackParams& p) {
    BoardStrip b;
    b.turn = turn;
    Bounds2 frame;
    std::vector<Path> rings;
    for (int i : on_board) {
        rings.push_back(
            transformed({packed_outer(placed[size_t(i)].outline, p.kerf)}, turn, {})[0]);
        frame.add(bounds(rings.back()));
    }
    for (size_t k = 0; k < rings.size(); ++k) {
        const Vec2 m = bounds(rings[k]).min;
        NestItem it;
        it.id = int(k);
        it.orientations = {0, 90, 180, 270};
        for (Vec2 v : rings[k]) it.shape.push_back(v - m);
        b.inst.items.push_back(std::move(it));
        b.corner.push_back(Vec2{0, 0} - m);
        b.start.placements.push_back({int(k), 0, m - frame.min});
    }
    // A little room across: the search's grid outlines are grown by its rounding, so parts that
    // touch in the raster overlap by a hundredth of a millimetre there.
    b.inst.strip_height = frame.size().y + p.room;
    b.start.length = frame.size().x;
    return b;
}

// The search's placements back in board coordinates: item k's outline turned by `rotation`,
// shifted by the placement's translation and back out of the turned frame.
BoardPacking to_board(const BoardStrip& b, const NestResult& r) {
    BoardPacking out;
    out.quarters.resize(b.inst.items.size());
    out.shift.resize(b.inst.items.size());
    for (const NestPlacement& pl : r.placements) {
        const int q = ((int(std::lround(pl.rotation / 90.0)) % 4) + 4) % 4;
        const size_t k = size_t(pl.item);
        out.quarters[k] = q;
        out.shift[k] = quarter_turned(quarter_turned(b.corner[k], q) + pl.translation, 4 - b.turn);
    }
    return out;
}

// The strip of `b` shortened from its start by the overlap-minimisation search (strip_search.h),
// on a budget of moves: no longer than the start, or nothing when the start does not separate.
std::optional<NestResult> shorten(const BoardStrip& b, const RepackParams& p, std::uint64_t seed,
                                  const Deadline& deadline) {
    const StripModel model = build_strip_model(b.inst);
    StripState s;
    if (!state_from_result(model, b.inst, b.start, s)) return {};
    // The run's own cap is on this thread's CPU time, so that a loaded machine does not change
    // the plan; a --seconds deadline (wall clock) is ended on the CPU time left before it.
    Stopwatch clock(Stopwatch::Clock::ThreadCpu);
    double until = p.run_seconds;
    if (deadline.clock) until = std::min(until, deadline.until - deadline.clock->seconds());
    SearchBudget budget{&clock, until, p.max_moves, 0};
    Rng rng(seed);
    StripSearchParams sp;
    Separator first(model, sp.separator);
    const std::int64_t length = used_length(model, s) + std::int64_t(p.room * model.scale);
    if (!first.separate(s, length, rng, budget)) return {};
    budget.max_moves += p.max_moves;  // the separation of the start is not the search's
    StripState shorter = shrink_strip(model, s, sp, rng, budget);
    // The search may end on a state longer than it started from (seen on 4-part boards):
    // the start is kept then.
    if (used_length(model, shorter) <= used_length(model, s)) s = std::move(shorter);
    NestResult r = result_from_state(model, b.inst, s);
    if (!validate_nest(b.inst, r).ok()) return {};
    return r;
}

// The parts of `on_board` moved as `bp`, pressed to the board's origin; false when they leave
// the board.
bool apply_packing(std::vector<PlacedPart>& placed, const std::vector<int>& on_board,
                   const BoardPacking& bp, const BoardMm& board, double kerf) {
    Bounds2 box;
    for (size_t k = 0; k < on_board.size(); ++k) {
        PlacedPart& pp = placed[size_t(on_board[k])];
        pp.outline = transformed(pp.outline, bp.quarters[k], bp.shift[k]);
        pp.marks = transformed(pp.marks, bp.quarters[k], bp.shift[k]);
        box.add(bounds(cut_paths(pp.outline, kerf)));
    }
    const Vec2 to_origin = Vec2{0, 0} - box.min;
    for (int i : on_board) {
        placed[size_t(i)].outline = translate(placed[size_t(i)].outline, to_origin);
        placed[size_t(i)].marks = translate(placed[size_t(i)].marks, to_origin);
    }
    const Vec2 size = box.size();
    return size.x <= board.w + 1e-9 && size.y <= board.h + 1e-9;
}

}  // namespace

PlanCheck check_plan(const std::vector<PlacedPart>& placed, const std::vector<BoardMm>& boards,
                     double kerf) {
    PlanCheck c;
    std::vector<Paths> cut;
    std::vector<Bounds2> box;
    for (const PlacedPart& p : placed) {
        cut.push_back(cut_paths(p.outline, kerf));
        box.push_back(bounds(cut.back()));
        const double eps = 1e-6;
        const bool on = p.board >= 0 && p.board < int(boards.size());
        if (!on || box.back().min.x < -eps || box.back().min.y < -eps ||
            box.back().max.x > boards[size_t(p.board)].w + eps ||
            box.back().max.y > boards[size_t(p.board)].h + eps)
            ++c.outside;
    }
    for (size_t a = 0; a < placed.size(); ++a)
        for (size_t b = a + 1; b < placed.size(); ++b) {
            if (placed[a].board != placed[b].board) continue;
            if (box[a].max.x <= box[b].min.x || box[b].max.x <= box[a].min.x ||
                box[a].max.y <= box[b].min.y || box[b].max.y <= box[a].min.y)
                continue;
            // Holes are free space; the tolerance is a micron-wide sliver along a shared edge.
            const double tol = 1e-6 * std::min(std::abs(area(cut[a])), std::abs(area(cut[b])));
            if (std::abs(area(intersection(cut[a], cut[b]))) > tol) ++c.overlapping_pairs;
        }
    return c;
}

std::vector<double> board_box_areas(const std::vector<PlacedPart>& placed, int boards) {
    std::vector<Bounds2> box(size_t(std::max(0, boards)));
    for (const PlacedPart& p : placed)
        if (p.board >= 0 && p.board < boards) box[size_t(p.board)].add(bounds(p.outline));
    std::vector<double> a;
    for (const Bounds2& b : box) a.push_back(b.empty() ? 0 : b.max.x * b.max.y);
    return a;
}

double plan_usage(const std::vector<PlacedPart>& placed, int boards) {
    double parts = 0, total = 0;
    for (const PlacedPart& p : placed) parts += area(p.outline);
    for (double a : board_box_areas(placed, boards)) total += a;
    return total > 0 ? parts / total : 0;
}

FinalPlan repack_boards(const FinalPlan& plan, const std::vector<BoardMm>& boards,
                        const RepackParams& params, const Deadline& deadline, RepackStats* stats) {
    FinalPlan out = plan;
    out.exact_boards.assign(boards.size(), 0);
    if (!params.enabled) return out;
    const int nb = int(boards.size());
    for (int b = 0; b < nb; ++b) {
        std::vector<int> on_board;
        for (size_t i = 0; i < plan.placed.size(); ++i)
            if (plan.placed[i].board == b) on_board.push_back(int(i));
        if (on_board.empty()) continue;
        double best = board_box_areas(out.placed, nb)[size_t(b)];
        // Along x, then across from the layout that left: each run starts from the best.
        int turn = 0;
        for (; turn < 2 && !deadline.passed(); ++turn) {
            const BoardStrip strip = board_strip(out.placed, on_board, turn, params);
            const std::uint64_t seed = derive_seed(params.seed, std::uint64_t(2 * b + turn));
            const std::optional<NestResult> r = shorten(strip, params, seed, deadline);
            if (!r) continue;
            std::vector<PlacedPart> trial = out.placed;
            if (!apply_packing(trial, on_board, to_board(strip, *r), boards[size_t(b)],
                               params.kerf))
                continue;
            const double a = board_box_areas(trial, nb)[size_t(b)];
            if (a < best * (1 - 1e-9) && check_plan(trial, boards, params.kerf).ok()) {
                best = a;
                out.placed = std::move(trial);
                out.exact_boards[size_t(b)] = 1;
            }
        }
        if (stats) {
            stats->tried += turn == 2;
            stats->kept += out.exact_boards[size_t(b)];
        }
    }
    out.usage = plan_usage(out.placed, nb);
    return out;
}

}  // namespace fab::furniture
