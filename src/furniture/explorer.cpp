#include "furniture/explorer.h"

#include <cmath>

namespace fab::furniture {

Explorer::Explorer(const DesignModel& m, const std::vector<Board>& b, const ExplorationParams& p,
                   std::vector<int> o, Rng r)
    : model(m), free(m.free_parameters()), boards(b), params(p), order(std::move(o)), rng(r) {}

const std::vector<PartRasters>& Explorer::rasters(const std::vector<double>& x) {
    std::vector<PartGeometry> g = model.evaluate(x);
    outlines_.resize(g.size());
    rasters_.resize(g.size());
    for (size_t i = 0; i < g.size(); ++i) {
        if (!rasters_[i].orientations.empty() && outlines_[i] == g[i].outline) continue;
        outlines_[i] = g[i].outline;
        rasters_[i] = rasterize_orientations(g[i].outline, params.pixel, params.orientations);
    }
    return rasters_;
}

Layout Explorer::dock(const std::vector<double>& x) {
    ++dockings;
    return furniture::dock(rasters(x), order, boards, params.docking);
}

Layout Explorer::slide(const Layout& l, const std::vector<double>& x) {
    ++slides;
    return furniture::slide(l, order, rasters(x), boards, params.slide);
}

int Explorer::plane_size(const Layout& l, int material_size) const {
    int part = material_size / 2, axis = material_size % 2;
    double deg = params.orientations[l.parts[part].orientation];
    bool swapped = std::lround(deg / 90.0) % 2 != 0;
    return 2 * part + (swapped ? 1 - axis : axis);
}

}  // namespace fab::furniture
