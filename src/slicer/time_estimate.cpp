#include "slicer/time_estimate.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace fab::slicer {

MachineLimits machine_limits(const PrintSettings& s) {
    MachineLimits m;
    m.accel_extruding = s.max_acceleration_extruding;
    m.accel_travel = s.max_acceleration_travel;
    m.accel_retracting = s.max_acceleration_retracting;
    m.accel_x = s.max_acceleration_x;
    m.accel_y = s.max_acceleration_y;
    m.accel_z = s.max_acceleration_z;
    m.accel_e = s.max_acceleration_e;
    m.feed_x = s.max_feedrate_x;
    m.feed_y = s.max_feedrate_y;
    m.feed_z = s.max_feedrate_z;
    m.feed_e = s.max_feedrate_e;
    m.jerk_x = s.max_jerk_x;
    m.jerk_y = s.max_jerk_y;
    m.jerk_z = s.max_jerk_z;
    m.jerk_e = s.max_jerk_e;
    return m;
}

namespace {

using Axes = std::array<double, 4>;  // X, Y, Z, E

struct Block {
    double length = 0, cruise = 0, accel = 0;
    double safe = 0;  // entry speed from rest: no axis starts faster than its jerk
    Axes axis_speed{};
    double entry = 0, max_entry = 0;
    bool nominal = false;  // can reach the cruise speed from the safe speed within the block
};

// The speed from which `accel` over `length` reaches `target`.
double allowable(double accel, double target, double length) {
    return std::sqrt(std::max(0.0, target * target + 2 * accel * length));
}

double trapezoid(const Block& b, double vi, double vo) {
    double a = b.accel, v = b.cruise, L = b.length;
    double da = (v * v - vi * vi) / (2 * a), dd = (v * v - vo * vo) / (2 * a);
    if (da + dd <= L) return (v - vi) / a + (v - vo) / a + (L - da - dd) / v;
    da = std::clamp((2 * a * L - vi * vi + vo * vo) / (4 * a), 0.0, L);  // no cruise
    double vp = std::sqrt(std::max(0.0, vi * vi + 2 * a * da));
    return std::max(0.0, vp - vi) / a + std::max(0.0, vp - vo) / a;
}

// Marlin's classic jerk rule at the junction of two blocks: the lower cruise speed, scaled down
// until no axis changes speed by more than its jerk.
double junction_speed(const Block& p, const Block& q, const Axes& jerk) {
    bool slowing = p.cruise > q.cruise;
    double factor = slowing ? q.cruise / p.cruise : p.cruise / q.cruise;
    double v = slowing ? q.cruise : p.cruise, scale = 1;
    bool limited = false;
    for (size_t a = 0; a < 4; ++a) {
        double out = p.axis_speed[a] * (slowing ? factor : 1), in = q.axis_speed[a];
        if (limited) out *= scale, in *= scale;
        double j = out > in ? ((in > 0 || out < 0) ? out - in : std::max(out, -in))
                            : ((in < 0 || out > 0) ? in - out : std::max(-out, in));
        if (j > jerk[a]) scale *= jerk[a] / j, limited = true;
    }
    if (limited) v *= scale;
    // not coasting: both ends stop and start anyway, so each starts from its safe speed
    if (p.safe > 0.99 * v && q.safe > 0.99 * v) v = q.safe;
    return v;
}

Block make_block(const Move& mv, const MachineLimits& m) {
    Axes d{mv.delta.x, mv.delta.y, mv.delta.z, mv.e};
    const Axes feeds{m.feed_x, m.feed_y, m.feed_z, m.feed_e};
    const Axes accels{m.accel_x, m.accel_y, m.accel_z, m.accel_e};
    const Axes jerks{m.jerk_x, m.jerk_y, m.jerk_z, m.jerk_e};
    Block b;
    b.length = norm(mv.delta);
    bool e_only = b.length < 1e-9;
    if (e_only) b.length = std::abs(mv.e);
    b.accel = e_only ? m.accel_retracting : mv.e > 0 ? m.accel_extruding : m.accel_travel;
    double v = std::max(mv.speed, 1e-3), scale = 1;
    for (size_t a = 0; a < 4; ++a) {
        double u = std::abs(d[a]) / b.length;
        if (v * u > feeds[a]) scale = std::min(scale, feeds[a] / (v * u));
        if (u > 0 && b.accel * u > accels[a]) b.accel = accels[a] / u;
    }
    b.cruise = v * scale;
    b.safe = b.cruise;
    for (size_t a = 0; a < 4; ++a) {
        b.axis_speed[a] = b.cruise * d[a] / b.length;
        if (std::abs(b.axis_speed[a]) > jerks[a]) b.safe = std::min(b.safe, jerks[a]);
    }
    return b;
}

// Backward then forward pass over the planned blocks; then the time of the first `count`
// blocks, removed from the plan (the last ones wait for the moves after them).
double settle(std::vector<Block>& blocks, size_t count) {
    const size_t n = blocks.size();
    for (size_t k = n > 0 ? n - 1 : 0; k-- > 0;) {  // room to slow down for the next block
        Block &b = blocks[k], &next = blocks[k + 1];
        if (b.entry == b.max_entry) continue;
        b.entry = !b.nominal && b.max_entry > next.entry
                      ? std::min(b.max_entry, allowable(b.accel, next.entry, b.length))
                      : b.max_entry;
    }
    for (size_t k = 1; k < n; ++k) {  // room to speed up from the previous block
        const Block& p = blocks[k - 1];
        if (!p.nominal && p.entry < blocks[k].entry)
            blocks[k].entry = std::min(blocks[k].entry, allowable(p.accel, p.entry, p.length));
    }
    double t = 0;
    for (size_t k = 0; k < count; ++k)
        t +=
            trapezoid(blocks[k], blocks[k].entry, k + 1 < n ? blocks[k + 1].entry : blocks[k].safe);
    blocks.erase(blocks.begin(), blocks.begin() + long(count));
    return t;
}

}  // namespace

double estimate_time(const std::vector<Move>& moves, const MachineLimits& m) {
    // a plan of a few thousand moves, as a firmware's queue: the whole print's would take memory
    constexpr size_t kPlan = 4096, kLookAhead = 64;
    const Axes jerks{m.jerk_x, m.jerk_y, m.jerk_z, m.jerk_e};
    std::vector<Block> blocks;
    double t = 0;
    for (const Move& mv : moves) {
        if (norm(mv.delta) < 1e-9 && std::abs(mv.e) < 1e-9) continue;
        Block b = make_block(mv, m);
        double v = blocks.empty() ? b.safe : junction_speed(blocks.back(), b, jerks);
        double reach = allowable(b.accel, b.safe, b.length);
        b.entry = std::min(v, reach);
        b.max_entry = v;
        b.nominal = b.cruise <= reach;
        blocks.push_back(b);
        if (blocks.size() >= kPlan) t += settle(blocks, kPlan - kLookAhead);
    }
    return t + settle(blocks, blocks.size());
}

}  // namespace fab::slicer
