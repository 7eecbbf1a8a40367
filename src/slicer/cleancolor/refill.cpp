// Thesis 1.4.5 "Triggering refill".
#include "slicer/cleancolor/refill.h"

#include <algorithm>
#include <cmath>

namespace fab::cleancolor {

double refill_volume(double length, const RefillParams& p) {
    const double h = p.layer_height;
    const double area = (p.max_width - h) * h + kPi / 4 * h * h;  // bead of max_width (flow.h)
    return std::min(p.volume, length * std::max(area, 1e-6));
}

double refill_speed(double length, const RefillParams& p, double volume) {
    const double f = p.filament_diameter;
    const double v = volume > 0 ? volume : refill_volume(length, p);
    const double s = length * p.extrusion_speed * kPi * f * f / (4 * v);
    return std::min(s, p.max_speed);
}

double refill_filament(const RefillParams& p) {
    const double f = p.filament_diameter;
    return p.volume / (kPi * f * f / 4);
}

namespace {

double length_of(const Path& p, size_t a, size_t b) {
    double len = 0;
    for (size_t k = a + 1; k <= b; ++k) len += distance(p[k - 1], p[k]);
    return len;
}

}  // namespace

std::vector<Move> split_refills(const Path& travel, int next_extruder, const Bitmap& channel,
                                const std::vector<Vec2>& offsets, const RefillParams& params) {
    std::vector<Move> out;
    const size_t n = travel.size();
    auto in_channel = [&](size_t k, int e) {
        Vec2 q = travel[k] + offsets[e];
        return channel.get(channel.frame.col(q.x), channel.frame.row(q.y)) != 0;
    };
    // Longest-first is not needed: one pass, preferring next_extruder at every vertex.
    std::vector<int> who(n, -1);
    for (size_t k = 0; k < n; ++k) {
        if (in_channel(k, next_extruder))
            who[k] = next_extruder;
        else
            for (int e = 0; e < int(offsets.size()); ++e)
                if (in_channel(k, e)) {
                    who[k] = e;
                    break;
                }
    }
    size_t start = 0;  // first vertex of the current travel piece
    auto push_travel = [&](size_t a, size_t b) {
        if (b <= a) return;
        Move m;
        m.travel = true;
        m.extruder = next_extruder;
        m.points.assign(travel.begin() + a, travel.begin() + b + 1);
        out.push_back(std::move(m));
    };
    size_t k = 0;
    while (k < n) {
        if (who[k] < 0) {
            ++k;
            continue;
        }
        size_t e = k;
        while (e + 1 < n && who[e + 1] == who[k]) ++e;
        const double len = length_of(travel, k, e);
        if (len >= params.min_length) {
            push_travel(start, k);
            Move m;
            m.travel = false;
            m.role = Role::Refill;
            m.extruder = who[k];
            for (size_t v = k; v <= e; ++v) m.points.push_back(travel[v] + offsets[who[k]]);
            m.speed = refill_speed(len, params);
            m.filament_mm = params.extrusion_speed * len / m.speed;  // e · time
            out.push_back(std::move(m));
            start = e;
        }
        k = e + 1;
    }
    push_travel(start, n - 1);
    if (out.empty()) {  // a single-point travel
        Move m;
        m.travel = true;
        m.extruder = next_extruder;
        m.points = travel;
        out.push_back(std::move(m));
    }
    return out;
}

}  // namespace fab::cleancolor
