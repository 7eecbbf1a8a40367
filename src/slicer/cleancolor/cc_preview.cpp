#include "slicer/cleancolor/cc_preview.h"

#include <algorithm>

#include "slicer/preview.h"

namespace fab::cleancolor {

Image render_clean_color_layer(const slicer::Layer& layer, const Bounds2& view, double ppm,
                               int max_size) {
    Vec2 size = view.size();
    const double scale = std::min(ppm, max_size / std::max({size.x, size.y, 1.0}));
    const int w = std::max(1, int(size.x * scale) + 1), h = std::max(1, int(size.y * scale) + 1);
    Image img(w, h, {250, 250, 250});
    auto px = [&](Vec2 q) { return Vec2{(q.x - view.min.x) * scale, (view.max.y - q.y) * scale}; };
    static const Rgb region[] = {
        {255, 214, 170}, {175, 200, 255}, {190, 235, 190}, {235, 190, 235}};
    static const Rgb ink[] = {{230, 110, 20}, {30, 80, 220}, {20, 160, 60}, {180, 40, 180}};
    for (const slicer::LayerRegion& r : layer.regions)
        img.fill_polygon(r.slices, scale, view.min, region[std::clamp(r.extruder, 0, 3)]);
    auto draw = [&](const Path& p, bool closed, Rgb c, int thick) {
        const size_t n = p.size(), count = closed ? n : n - 1;
        for (size_t k = 0; k < count && n > 1; ++k) {
            Vec2 a = px(p[k]), b = px(p[(k + 1) % n]);
            img.line(a.x, a.y, b.x, b.y, c, thick);
        }
    };
    for (const slicer::ExtrusionPath& e : layer.paths) {
        if (e.travel) continue;
        Rgb c =
            e.role == slicer::Role::Rampart ? Rgb{200, 0, 0} : ink[std::clamp(e.extruder, 0, 3)];
        int thick = std::max(1, int(e.width * scale * 0.6 + 0.5));
        if (e.role == slicer::Role::Refill) c = {0, 0, 0}, thick = std::max(3, thick * 2);
        draw(e.polyline, e.closed, c, thick);
    }
    for (const slicer::ExtrusionPath& e : layer.paths)
        if (e.travel) draw(e.polyline, false, {90, 220, 0}, 1);
    for (const slicer::ExtrusionPath& e : layer.paths)
        if (!e.travel && e.closed && slicer::is_perimeter(e.role) && !e.polyline.empty()) {
            Vec2 c = px(e.polyline.front());
            const int r = std::max(2, int(scale * 0.3));
            for (int dy = -r - 1; dy <= r + 1; ++dy)
                for (int dx = -r - 1; dx <= r + 1; ++dx) {
                    int d2 = dx * dx + dy * dy;
                    if (d2 <= r * r)
                        img.set(int(c.x) + dx, int(c.y) + dy, {255, 255, 255});
                    else if (d2 <= (r + 1) * (r + 1))
                        img.set(int(c.x) + dx, int(c.y) + dy, {0, 0, 0});
                }
        }
    return img;
}

std::vector<std::string> write_clean_color_previews(const std::vector<slicer::Layer>& layers,
                                                    const std::string& dir,
                                                    const std::vector<int>& which) {
    return slicer::write_layer_pngs(layers, dir, which, false,
                                    [](const slicer::Layer& l, const Bounds2& view) {
                                        return render_clean_color_layer(l, view);
                                    });
}

}  // namespace fab::cleancolor
