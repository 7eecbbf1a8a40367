// Thesis 1.6: curvature-based seams, concave corners first.
#include "slicer/cleancolor/seams.h"

#include <algorithm>
#include <cmath>

namespace fab::cleancolor {

std::vector<double> turning_angles(const Path& ring, double window) {
    const int n = int(ring.size());
    std::vector<double> turn(n, 0.0), out(n, 0.0);
    if (n < 3) return out;
    for (int k = 0; k < n; ++k) {
        Vec2 a = ring[(k + n - 1) % n], b = ring[k], c = ring[(k + 1) % n];
        Vec2 u = b - a, v = c - b;
        if (norm(u) == 0 || norm(v) == 0) continue;
        turn[k] = std::atan2(cross(u, v), dot(u, v));
    }
    // Sum the turns of the vertices within `window` of arc length on each side.
    for (int k = 0; k < n; ++k) {
        double sum = turn[k], left = 0, right = 0;
        for (int s = 1; s < n / 2; ++s) {
            left += distance(ring[(k - s + 1 + n) % n], ring[(k - s + n) % n]);
            if (left > window) break;
            sum += turn[(k - s + n) % n];
        }
        for (int s = 1; s < n / 2; ++s) {
            right += distance(ring[(k + s - 1) % n], ring[(k + s) % n]);
            if (right > window) break;
            sum += turn[(k + s) % n];
        }
        out[k] = sum;
    }
    return out;
}

std::vector<double> seam_costs(const Path& ring, bool material_left, const SeamParams& params) {
    std::vector<double> t = turning_angles(ring, params.window);
    std::vector<double> cost(ring.size(), 1.0);
    const double min_turn = deg2rad(params.min_turn_deg);
    for (size_t k = 0; k < t.size(); ++k) {
        // Material on the left: a left turn is a convex corner, a right turn a concave one.
        double convex = material_left ? t[k] : -t[k];
        double a = std::fabs(convex);
        if (a < min_turn) continue;
        double score = convex < 0 ? params.concave_weight * a : a;  // up to 2π
        cost[k] = std::clamp(1.0 - score / (params.concave_weight * kPi / 2), 0.0, 1.0);
    }
    return cost;
}

int seam_vertex(const Path& ring, bool material_left, const SeamParams& params) {
    std::vector<double> c = seam_costs(ring, material_left, params);
    if (c.empty()) return 0;
    return int(std::min_element(c.begin(), c.end()) - c.begin());
}

bool material_on_left(const Path& ring, const Paths& solid) {
    // Probe beside the longest segment, a little to its left.
    const int n = int(ring.size());
    int best = 0;
    double len = -1;
    for (int k = 0; k < n; ++k) {
        double l = distance(ring[k], ring[(k + 1) % n]);
        if (l > len) len = l, best = k;
    }
    if (len <= 0) return true;
    Vec2 a = ring[best], b = ring[(best + 1) % n];
    Vec2 mid = (a + b) * 0.5, left = perp((b - a) / len);
    double eps = std::min(0.1, len / 4);
    bool l_in = point_in_paths(mid + left * eps, solid);
    bool r_in = point_in_paths(mid - left * eps, solid);
    if (l_in != r_in) return l_in;
    return signed_area(ring) > 0;  // CCW outers / CW holes keep material on the left
}

}  // namespace fab::cleancolor
