// Thesis 1.2 "Optimizing print azimuth": Θmin = argmin_Θ (I_R(Θ) + I_L(Θ)) on layer images.
#include "slicer/cleancolor/azimuth.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>

#include "core/bitmap.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

Vec2 layers_center(const std::vector<ColorLayer>& layers) {
    Bounds2 b;
    for (const ColorLayer& l : layers)
        for (const Paths& r : l.regions) b.add(bounds(r));
    return b.empty() ? Vec2{} : b.center();
}

void rotate_layers(std::vector<ColorLayer>& layers, double theta_deg, Vec2 center) {
    const double t = deg2rad(theta_deg);
    for (ColorLayer& l : layers) {
        for (Paths& r : l.regions) r = rotate(r, t, center);
        for (Stroke& s : l.strokes)
            for (Vec2& p : s.points) p = center + rotate(p - center, t);
    }
}

namespace {

std::vector<int> sampled_layers(size_t n, int max_layers) {
    std::vector<int> idx;
    if (max_layers <= 0 || int(n) <= max_layers) {
        for (size_t k = 0; k < n; ++k) idx.push_back(int(k));
        return idx;
    }
    for (int k = 0; k < max_layers; ++k) idx.push_back(int((k + 0.5) * n / max_layers));
    return idx;
}

double layer_interference(const ColorLayer& layer, const std::vector<Vec2>& offsets, double t,
                          Vec2 center, double res) {
    const int ne = int(layer.regions.size());
    std::vector<Paths> rot(ne);
    Bounds2 b;
    for (int e = 0; e < ne; ++e) {
        rot[e] = rotate(layer.regions[e], t, center);
        b.add(bounds(rot[e]));
    }
    if (b.empty()) return 0;
    // Frame anchored at the turned layer's own corner: translating the input changes nothing.
    GridFrame f = GridFrame::covering(b, res, 2);
    std::vector<Bitmap> img(ne);
    for (int e = 0; e < ne; ++e) img[e] = rasterize(rot[e], f);
    // Per idle nozzle i, the material of every colour but i's (rasterize writes 0 or 1): with
    // two colours the other one's image itself.
    const int idle = std::min(int(offsets.size()), ne);
    std::vector<Bitmap> unions(ne > 2 ? idle : 0);
    std::vector<const Bitmap*> others(idle);
    for (int i = 0; i < idle; ++i) {
        if (ne == 2) {
            others[i] = &img[1 - i];
            continue;
        }
        unions[i] = Bitmap(f, 0);
        std::uint8_t* u = unions[i].data.data();
        const size_t n = unions[i].data.size();
        for (int o = 0; o < ne; ++o) {
            if (o == i) continue;
            const std::uint8_t* src = img[o].data.data();
            for (size_t p = 0; p < n; ++p) u[p] |= src[p];
        }
        others[i] = &unions[i];
    }
    // A pixel of e's region counts when idle nozzle i, shifted by its offset, lies over another
    // colour inside the frame: whole rows at a time (the same count as pixel by pixel).
    long count = 0;
    for (int e = 0; e < ne; ++e)
        for (int i = 0; i < idle; ++i) {
            if (i == e) continue;
            Vec2 d = offsets[i] - offsets[e];
            int si = int(std::lround(d.x / res)), sj = int(std::lround(d.y / res));
            const std::uint8_t* own = img[e].data.data();
            for_each_shifted_row(*others[i], si, sj, f.width, f.height,
                                 [&](int j, const std::uint8_t* src, int i0, int i1) {
                                     const std::uint8_t* row = own + size_t(j) * f.width;
                                     unsigned c = 0;  // a row has far fewer than 2^32 pixels
                                     for (int k = i0; k < i1; ++k) c += row[k] & src[k];
                                     count += c;
                                 });
        }
    return count * res * res;
}

}  // namespace

double interference_volume(const std::vector<ColorLayer>& layers, const std::vector<Vec2>& offsets,
                           double theta_deg, const AzimuthParams& params) {
    const std::vector<int> idx = sampled_layers(layers.size(), params.max_layers);
    const Vec2 center = layers_center(layers);
    const double t = deg2rad(theta_deg);
    std::vector<double> v(idx.size());
    tbb::parallel_for(size_t(0), idx.size(), [&](size_t k) {
        const ColorLayer& l = layers[idx[k]];
        v[k] = layer_interference(l, offsets, t, center, params.resolution) * l.height;
    });
    double sum = 0;
    for (double x : v) sum += x;
    return idx.empty() ? 0 : sum * double(layers.size()) / double(idx.size());
}

AzimuthResult optimize_azimuth(const std::vector<ColorLayer>& layers,
                               const std::vector<Vec2>& offsets, const AzimuthParams& params) {
    AzimuthResult r;
    const double step = params.step_deg > 0 ? params.step_deg : 10;
    for (double a = 0; a < 360 - 1e-9; a += step) {
        r.angles_deg.push_back(a);
        r.volumes.push_back(interference_volume(layers, offsets, a, params));
    }
    r.volume_at_zero = r.volumes.empty() ? 0 : r.volumes[0];
    r.volume_best = r.volume_at_zero;
    for (size_t k = 0; k < r.volumes.size(); ++k)
        if (r.volumes[k] < r.volume_best - 1e-9) {  // ties keep the smaller angle
            r.volume_best = r.volumes[k];
            r.best_deg = r.angles_deg[k];
        }
    return r;
}

}  // namespace fab::cleancolor
