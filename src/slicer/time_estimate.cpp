#include "slicer/time_estimate.h"

#include <algorithm>
#include <cmath>

namespace fab::slicer {

MachineLimits machine_limits(const PrintSettings& s) {
    MachineLimits m;
    m.accel_extruding = s.max_acceleration_extruding;
    m.accel_travel = s.max_acceleration_travel;
    m.accel_x = s.max_acceleration_x;
    m.accel_y = s.max_acceleration_y;
    m.accel_z = s.max_acceleration_z;
    m.feed_x = s.max_feedrate_x;
    m.feed_y = s.max_feedrate_y;
    m.feed_z = s.max_feedrate_z;
    m.feed_e = s.max_feedrate_e;
    m.jerk_xy = std::min(s.max_jerk_x, s.max_jerk_y);
    return m;
}

namespace {

struct Block {
    double length, speed, accel;
    Vec3 dir;
    double entry = 0, exit = 0;
};

double trapezoid(const Block& b) {
    double v = b.speed, a = b.accel, vi = b.entry, vo = b.exit, L = b.length;
    double da = (v * v - vi * vi) / (2 * a), dd = (v * v - vo * vo) / (2 * a);
    if (da + dd <= L) return (v - vi) / a + (v - vo) / a + (L - da - dd) / v;
    double vp = std::sqrt(std::max(0.0, (2 * a * L + vi * vi + vo * vo) / 2));
    vp = std::max(vp, std::max(vi, vo));
    return std::max(0.0, (vp - vi) / a) + std::max(0.0, (vp - vo) / a);
}

double run(std::vector<Block>& blocks, double jerk) {
    if (blocks.empty()) return 0;
    size_t n = blocks.size();
    // junction limits
    std::vector<double> vmax(n + 1, 0);
    vmax[0] = std::min(jerk, blocks[0].speed);
    vmax[n] = std::min(jerk, blocks[n - 1].speed);
    for (size_t k = 1; k < n; ++k) {
        const Block &p = blocks[k - 1], &q = blocks[k];
        double v = std::min(p.speed, q.speed);
        for (int a = 0; a < 2; ++a) {
            double du = std::abs(p.dir[a] - q.dir[a]);
            if (du > 1e-9) v = std::min(v, jerk / du);
        }
        vmax[k] = v;
    }
    // backward then forward pass
    for (size_t k = n; k-- > 0;)
        vmax[k] = std::min(vmax[k], std::sqrt(vmax[k + 1] * vmax[k + 1] + 2 * blocks[k].accel * blocks[k].length));
    for (size_t k = 0; k < n; ++k)
        vmax[k + 1] = std::min(vmax[k + 1], std::sqrt(vmax[k] * vmax[k] + 2 * blocks[k].accel * blocks[k].length));
    double t = 0;
    for (size_t k = 0; k < n; ++k) {
        blocks[k].entry = vmax[k];
        blocks[k].exit = vmax[k + 1];
        t += trapezoid(blocks[k]);
    }
    blocks.clear();
    return t;
}

}  // namespace

double estimate_time(const std::vector<Move>& moves, const MachineLimits& m) {
    double total = 0;
    std::vector<Block> blocks;
    for (const Move& mv : moves) {
        double len = norm(mv.delta);
        if (len < 1e-9) {
            if (std::abs(mv.e) > 0) {
                total += run(blocks, m.jerk_xy);
                total += std::abs(mv.e) / std::min(std::max(mv.speed, 1e-3), m.feed_e);
            }
            continue;
        }
        Vec3 u = mv.delta / len;
        double v = std::max(mv.speed, 1e-3);
        double feeds[3] = {m.feed_x, m.feed_y, m.feed_z};
        double accels[3] = {m.accel_x, m.accel_y, m.accel_z};
        double a = mv.extruding ? m.accel_extruding : m.accel_travel;
        for (int k = 0; k < 3; ++k) {
            if (std::abs(u[k]) < 1e-12) continue;
            v = std::min(v, feeds[k] / std::abs(u[k]));
            a = std::min(a, accels[k] / std::abs(u[k]));
        }
        if (std::abs(u.z) > 0.5) {  // Z moves stand alone
            total += run(blocks, m.jerk_xy);
            Block b{len, v, a, u};
            b.entry = b.exit = 0;
            total += trapezoid(b);
            continue;
        }
        blocks.push_back({len, v, a, u});
    }
    return total + run(blocks, m.jerk_xy);
}

}  // namespace fab::slicer
