#include "mechanism/fit.h"

#include <algorithm>

namespace fab::mechanism {

double fit_scene(Scene& scene, const FitParams& params) {
    Bounds2 b = scene_bounds(scene);
    Vec2 size = b.size();
    double extent = std::max(size.x, size.y);
    if (b.empty() || extent <= 0) return 1.0;
    const double k = params.size_mm / extent;
    const Vec2 origin = b.min;
    auto map = [&](Vec2 p) { return (p - origin) * k; };
    for (Part& p : scene.parts) {
        p.pose.position = map(p.pose.position);
        for (Path& ring : p.shape)
            for (Vec2& v : ring) v = v * k;
    }
    for (Joint& j : scene.joints) j.anchor = map(j.anchor);
    scene.gravity = scene.gravity * k;
    return k;
}

}  // namespace fab::mechanism
