#include "furniture/separator.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fab::furniture {

double SearchBudget::fraction_used(double from, double to) const {
    return to > from ? std::clamp((position() - from) / (to - from), 0.0, 1.0) : 1.0;
}

namespace {

bool boxes_cross(const IBox& a, IPoint pa, const IBox& b, IPoint pb) {
    return a.x0 + pa.x < b.x1 + pb.x && b.x0 + pb.x < a.x1 + pa.x && a.y0 + pa.y < b.y1 + pb.y &&
           b.y0 + pb.y < a.y1 + pa.y;
}

bool boxes_cross(const IBox& a, const IBox& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

IBox moved(const IBox& b, IPoint p) {
    return {b.x0 + p.x, b.y0 + p.y, b.x1 + p.x, b.y1 + p.y};
}

std::int64_t draw(Rng& rng, std::int64_t lo, std::int64_t hi) {
    if (hi <= lo) return lo;
    return lo + std::int64_t(rng.uniform() * double(hi - lo + 1));
}

}  // namespace

Separator::Separator(const StripModel& model, const SeparatorParams& params)
    : m_(model), p_(params), n_(model.copies()) {
    for (const StripShape& s : m_.shapes) {
        double a = 0;
        const size_t k = s.ring.size();
        for (size_t v = 0; v < k; ++v) {
            const IPoint p = s.ring[v], q = s.ring[v + 1 == k ? 0 : v + 1];
            a += double(p.x) * double(q.y) - double(q.x) * double(p.y);
        }
        root_area_.push_back(std::sqrt(std::abs(0.5 * a)));
        diameter_.push_back(std::hypot(double(s.box.x1 - s.box.x0), double(s.box.y1 - s.box.y0)));
    }
    const size_t k = m_.shapes.size();
    pair_.resize(k * k);
    for (size_t a = 0; a < k; ++a)
        for (size_t b = 0; b < k; ++b)
            pair_[a * k + b] = {p_.epsilon * std::max(diameter_[a], diameter_[b]),
                                std::sqrt(root_area_[a] * root_area_[b])};
    // Grid cells about the size of an average copy.
    double size = 0;
    for (int c = 0; c < n_; ++c) {
        const std::vector<int>& options = m_.shapes_of_kind[m_.kind_of_copy[c]];
        if (options.empty()) continue;
        const IBox& b = m_.shapes[options.front()].box;
        size += double(std::max(b.x1 - b.x0, b.y1 - b.y0)) / n_;
    }
    cell_ = std::max<std::int64_t>(1, std::int64_t(size));
}

// A collision of penetration d between shapes a and b, after sparrow's quantification: a floor
// of a hundredth of the larger diameter (a sliver still counts, so that the search removes
// slivers rather than collecting them) and a factor growing with both parts' size (a large part
// in collision costs more than a small one).
double Separator::collision_value(double d, int a, int b) const {
    const Pair& p = pair_[size_t(a) * m_.shapes.size() + size_t(b)];
    return (d + p.floor) * p.factor;
}

IPoint Separator::clamp_into(int shape, IPoint q) const {
    const IBox& f = m_.shapes[shape].fit;
    return {std::clamp(q.x, f.x0, std::max(f.x0, length_ - f.x1)),
            std::clamp(q.y, f.y0, std::max(f.y0, m_.height - f.y1))};
}

// A shape wider than the strip's length cannot be clamped into it: the part beyond the right
// end counts as a collision with the wall, so that the search turns the copy to an orientation
// that fits rather than report a layout longer than asked for.
double Separator::wall_value(int shape, IPoint q) const {
    const std::int64_t beyond = q.x + m_.shapes[shape].fit.x1 - length_;
    return beyond > 0 ? collision_value(double(beyond), shape, shape) : 0;
}

// The weighted penetration of copy i placed as `shape` at q, stopping once above `cutoff`.
double Separator::evaluate(int i, int shape, IPoint q, double cutoff) const {
    const IBox box = moved(m_.shapes[shape].box, q);
    const double* w = &weight_[size_t(i) * n_];
    double total = wall_value(shape, q);
    grid_.any_near(box, [&](int j) {
        if (j == i || !boxes_cross(box, placed_box_[j])) return false;
        const int sj = s_->shape[j];
        const IPoint pj = s_->pos[j];
        const double d = penetration(m_.nfps->get(sj, shape), {q.x - pj.x, q.y - pj.y});
        if (!(d > 0)) return false;
        total += w[j] * collision_value(d, shape, sj);
        return total >= cutoff;
    });
    return total;
}

void Separator::refresh(int i) {
    const int si = s_->shape[i];
    const IPoint q = s_->pos[i];
    placed_box_[i] = moved(m_.shapes[si].box, q);
    grid_.place(i, placed_box_[i]);
    wall_[i] = wall_value(si, q);
    for (int j = 0; j < n_; ++j) {
        double d = 0;
        if (j != i) {
            const int sj = s_->shape[j];
            const IPoint pj = s_->pos[j];
            if (boxes_cross(placed_box_[i], placed_box_[j]))
                d = penetration(m_.nfps->get(sj, si), {q.x - pj.x, q.y - pj.y});
            if (d > 0) d = collision_value(d, si, sj);
        }
        overlap_[size_t(i) * n_ + j] = overlap_[size_t(j) * n_ + i] = d;
    }
}

void Separator::refresh_all() {
    placed_box_.resize(n_);
    wall_.assign(n_, 0);
    grid_.reset(n_, length_, m_.height, cell_);
    for (int i = 0; i < n_; ++i) placed_box_[i] = moved(m_.shapes[s_->shape[i]].box, s_->pos[i]);
    for (int i = 0; i < n_; ++i) refresh(i);
}

double Separator::total_overlap() const {
    double t = 0;
    for (int i = 0; i < n_; ++i) t += wall_[i];
    for (int i = 0; i < n_; ++i)
        for (int j = i + 1; j < n_; ++j) t += overlap_[size_t(i) * n_ + j];
    return t;
}

// Candidates along one axis through best.pos: where the line crosses the boundary of a
// neighbour's no-fit polygon (rounded either way to the grid) and the strip's walls, within a
// window around the current position; the least weighted overlap wins, ties going to the lower
// coordinate (denser towards the origin).
void Separator::line_search(int i, int axis, Candidate& best) const {
    const StripShape& si = m_.shapes[best.shape];
    const IBox& f = si.fit;
    const std::int64_t lo = axis == 0 ? f.x0 : f.y0;
    const std::int64_t hi = std::max(lo, axis == 0 ? length_ - f.x1 : m_.height - f.y1);
    const std::int64_t here = axis == 0 ? best.pos.x : best.pos.y;
    const std::int64_t reach =
        std::int64_t(p_.reach * double(std::max(si.box.x1 - si.box.x0, si.box.y1 - si.box.y0)));
    const std::int64_t w0 = std::max(lo, here - reach), w1 = std::min(hi, here + reach);
    crossings_.clear();
    crossings_.push_back(double(lo));
    crossings_.push_back(double(hi));
    // The copies whose box the moving box can meet along the window (with a margin for the
    // growth of inexact no-fit polygons beyond the boxes' sum).
    const std::int64_t margin = 8;
    const IBox swath = axis == 0 ? IBox{w0 + si.box.x0 - margin, best.pos.y + si.box.y0 - margin,
                                        w1 + si.box.x1 + margin, best.pos.y + si.box.y1 + margin}
                                 : IBox{best.pos.x + si.box.x0 - margin, w0 + si.box.y0 - margin,
                                        best.pos.x + si.box.x1 + margin, w1 + si.box.y1 + margin};
    grid_.any_near(swath, [&](int j) {
        if (j == i) return false;
        const int sj = s_->shape[j];
        const IPoint pj = s_->pos[j];
        const Nfp& nfp = m_.nfps->get(sj, best.shape);
        const std::int64_t at = axis == 0 ? best.pos.y - pj.y : best.pos.x - pj.x;
        const std::int64_t b0 = axis == 0 ? nfp.box.y0 : nfp.box.x0;
        const std::int64_t b1 = axis == 0 ? nfp.box.y1 : nfp.box.x1;
        if (at <= b0 || at >= b1) return false;
        const std::int64_t shift = axis == 0 ? pj.x : pj.y;
        const std::int64_t c0 = axis == 0 ? nfp.box.x0 : nfp.box.y0;
        const std::int64_t c1 = axis == 0 ? nfp.box.x1 : nfp.box.y1;
        if (c1 + shift < w0 || c0 + shift > w1) return false;
        const size_t before = crossings_.size();
        boundary_crossings(nfp, axis, at, crossings_);
        for (size_t k = before; k < crossings_.size(); ++k) crossings_[k] += double(shift);
        return false;
    });
    std::vector<std::int64_t>& values = values_;
    values.clear();
    for (double c : crossings_) {
        const std::int64_t a = std::int64_t(std::floor(c)), b = std::int64_t(std::ceil(c));
        if (a >= w0 && a <= w1) values.push_back(a);
        if (b != a && b >= w0 && b <= w1) values.push_back(b);
    }
    // Nearest first: the least displacement that resolves the collision, and a bounded cost.
    std::sort(values.begin(), values.end(), [&](std::int64_t a, std::int64_t b) {
        const std::int64_t da = a > here ? a - here : here - a, db = b > here ? b - here : here - b;
        return da != db ? da < db : a < b;
    });
    values.erase(std::unique(values.begin(), values.end()), values.end());
    int tried = 0;
    for (std::int64_t v : values) {
        if (v == here) continue;
        if (++tried > p_.line_candidates) break;
        const IPoint q = axis == 0 ? IPoint{v, best.pos.y} : IPoint{best.pos.x, v};
        const double e = evaluate(i, best.shape, q, best.value);
        if (e < best.value) best.pos = q, best.value = e;
        if (best.value == 0) return;
    }
}

// Slight collisions left by the samples and line searches: the shortest way out of each
// collision in turn (just beyond the nearest boundary point of the no-fit polygon), kept when
// it lowers the weighted overlap.
void Separator::escape(int i, Candidate& c) const {
    for (int j = 0; j < n_ && c.value > 0; ++j) {
        if (j == i) continue;
        const int sj = s_->shape[j];
        const IPoint pj = s_->pos[j];
        if (!boxes_cross(m_.shapes[c.shape].box, c.pos, m_.shapes[sj].box, pj)) continue;
        const IPoint rel{c.pos.x - pj.x, c.pos.y - pj.y};
        const IPoint out = nearest_exit(m_.nfps->get(sj, c.shape), rel);
        if (out == rel) continue;
        const IPoint q = clamp_into(c.shape, {out.x + pj.x, out.y + pj.y});
        const double e = evaluate(i, c.shape, q, c.value);
        if (e < c.value) c.pos = q, c.value = e;
    }
}

// The candidate to take among `descents` best samples and the current place, each refined by
// coordinate descent with exact line searches (as sparrow refines its few best samples).
void Separator::move(int i, Rng& rng) {
    Candidate best{s_->shape[i], s_->pos[i], 0};
    best.value = evaluate(i, best.shape, best.pos, 1e300);
    if (best.value == 0) return;
    const std::vector<int>& options = m_.shapes_of_kind[m_.kind_of_copy[i]];
    // The best samples so far, least value first; all start as the current place.
    std::vector<Candidate> top(size_t(std::max(1, p_.descents)), best);
    auto offer = [&](int shape, IPoint q) {
        q = clamp_into(shape, q);
        const double e = evaluate(i, shape, q, top.back().value);
        if (!(e < top.back().value)) return;
        size_t k = top.size() - 1;
        for (; k > 0 && e < top[k - 1].value; --k) top[k] = top[k - 1];
        top[k] = {shape, q, e};
    };
    for (int k = 0; k < p_.global_samples && top[0].value > 0; ++k) {
        const int shape = options[rng.below(int(options.size()))];
        const IBox& f = m_.shapes[shape].fit;
        offer(shape, {draw(rng, f.x0, length_ - f.x1), draw(rng, f.y0, m_.height - f.y1)});
    }
    const IBox& b = m_.shapes[best.shape].box;
    const std::int64_t r = std::max<std::int64_t>(1, std::max(b.x1 - b.x0, b.y1 - b.y0) / 4);
    for (int k = 0; k < p_.local_samples && top[0].value > 0; ++k) {
        const int shape = rng.below(4) == 0 ? options[rng.below(int(options.size()))] : best.shape;
        offer(shape, {best.pos.x + draw(rng, -r, r), best.pos.y + draw(rng, -r, r)});
    }
    top.push_back(best);
    Candidate* chosen = &top[0];
    for (size_t k = 0; k < top.size(); ++k) {
        Candidate& c = top[k];
        if (k > 0 && c.shape == top[k - 1].shape && c.pos == top[k - 1].pos) continue;
        for (int round = 0; round < p_.rounds && c.value > 0; ++round) {
            const double before = c.value;
            line_search(i, 0, c);
            if (c.value > 0) line_search(i, 1, c);
            if (!(c.value < before)) break;
        }
        if (c.value < chosen->value) chosen = &c;
        if (chosen->value == 0) break;
    }
    if (chosen->value > 0) escape(i, *chosen);
    s_->shape[i] = chosen->shape;
    s_->pos[i] = chosen->pos;
    refresh(i);
}

void Separator::update_weights() {
    double most = 0;
    for (double d : overlap_) most = std::max(most, d);
    if (most <= 0) return;
    for (size_t k = 0; k < overlap_.size(); ++k) {
        if (overlap_[k] > 0)
            weight_[k] *= p_.weight_low + (p_.weight_high - p_.weight_low) * overlap_[k] / most;
        else
            weight_[k] = std::max(1.0, weight_[k] * p_.weight_decay);
    }
}

double Separator::weighted_overlap() const {
    double t = 0;
    for (int i = 0; i < n_; ++i) t += wall_[i];
    for (int i = 0; i < n_; ++i)
        for (int j = i + 1; j < n_; ++j) {
            const size_t k = size_t(i) * n_ + j;
            if (overlap_[k] > 0) t += weight_[k] * overlap_[k];
        }
    return t;
}

// This separator's state (layout, overlaps, weights, broad phase) made a copy of `from`'s.
void Separator::load(const Separator& from) {
    *s_ = *from.s_;
    length_ = from.length_;
    overlap_ = from.overlap_;
    weight_ = from.weight_;
    placed_box_ = from.placed_box_;
    wall_ = from.wall_;
    grid_ = from.grid_;
}

// Sparrow's workers: `workers` sweeps from the same state, each on its own stream drawn from
// `rng`, in parallel; the state of least weighted overlap is kept (the first of equals, so that
// the outcome does not depend on the threads). Each sweep counts its moves on its own copy of
// the budget, and all of them are spent.
void Separator::sweep_best_of(Rng& rng, SearchBudget& budget) {
    const int k = p_.workers;
    if (int(workers_.size()) != k) {
        SeparatorParams single = p_;
        single.workers = 1;
        workers_.clear();
        worker_states_.assign(size_t(k), *s_);
        for (int w = 0; w < k; ++w) {
            workers_.push_back(std::make_unique<Separator>(m_, single));
            workers_.back()->s_ = &worker_states_[size_t(w)];
        }
    }
    std::vector<std::uint64_t> seeds(static_cast<size_t>(k));
    for (std::uint64_t& seed : seeds) seed = rng.next();
    std::vector<long> moves(static_cast<size_t>(k), 0);
    tbb::parallel_for(0, k, [&](int w) {
        Separator& worker = *workers_[size_t(w)];
        worker.load(*this);
        Rng own(seeds[size_t(w)]);
        SearchBudget local = budget;
        worker.sweep(own, local);
        moves[size_t(w)] = local.moves - budget.moves;
    });
    int best = 0;
    std::vector<double> value(static_cast<size_t>(k));
    for (int w = 0; w < k; ++w) {
        value[size_t(w)] = workers_[size_t(w)]->weighted_overlap();
        if (value[size_t(w)] < value[size_t(best)]) best = w;
        budget.moves += moves[size_t(w)];
    }
    load(*workers_[size_t(best)]);
}

bool Separator::in_collision(int i) const {
    if (wall_[i] > 0) return true;
    const double* o = &overlap_[size_t(i) * n_];
    return std::any_of(o, o + n_, [](double d) { return d > 0; });
}

// One pass over the colliding copies in random order; returns how many were moved.
int Separator::sweep(Rng& rng, SearchBudget& budget) {
    std::vector<int> colliding;
    for (int i = 0; i < n_; ++i)
        if (in_collision(i)) colliding.push_back(i);
    for (size_t k = colliding.size(); k > 1; --k)
        std::swap(colliding[k - 1], colliding[rng.below(int(k))]);
    int moved = 0;
    for (int i : colliding) {
        if (budget.over()) break;
        move(i, rng);
        ++budget.moves;
        ++moved;
    }
    return moved;
}

// Sparrow's strikes: a strike ends after `patience` sweeps without a gain of 2 % on the least
// overlap, and counts only when the strike itself gained less than 2 %; the search goes on
// from the least overlapping state, with the weights it has.
bool Separator::separate(StripState& s, std::int64_t length, Rng& rng, SearchBudget& budget) {
    s_ = &s;
    length_ = length;
    for (int i = 0; i < n_; ++i) s.pos[i] = clamp_into(s.shape[i], s.pos[i]);
    overlap_.assign(size_t(n_) * n_, 0);
    weight_.assign(size_t(n_) * n_, 1);
    refresh_all();
    least_ = total_overlap();
    if (least_ == 0) return true;
    StripState best = s;
    for (int strike = 0; strike < p_.strikes;) {
        const double initial = least_;
        int stale = 0;
        while (stale < p_.patience) {
            if (budget.over()) {
                s = best;
                return false;
            }
            if (p_.workers > 1)
                sweep_best_of(rng, budget);
            else
                sweep(rng, budget);
            const double t = total_overlap();
            if (t == 0) {
                least_ = 0;
                return true;
            }
            if (t < least_) {
                if (t < 0.98 * least_) stale = 0;
                least_ = t, best = s;
            } else {
                ++stale;
            }
            update_weights();
        }
        strike = least_ < 0.98 * initial ? 0 : strike + 1;
        s = best;
        refresh_all();
    }
    return false;
}

}  // namespace fab::furniture
