#include "furniture/explorer.h"

#include <cmath>

#include "furniture/cutting_plan.h"

namespace fab::furniture {

namespace {

bool same_geometry(const std::vector<PartGeometry>& a, const std::vector<PartGeometry>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].outline != b[i].outline || !(a[i].origin == b[i].origin) || !(a[i].u == b[i].u) ||
            !(a[i].v == b[i].v))
            return false;
    return true;
}

}  // namespace

Explorer::Explorer(const DesignModel& m, const std::vector<Board>& b, const ExplorationParams& p,
                   std::vector<int> o, Rng r)
    : model(m), free(m.free_parameters()), boards(b), params(p), order(std::move(o)), rng(r) {}

const PartRasters& Explorer::rasterized(const Paths& outline) {
    for (size_t k = cache_.size(); k-- > 0;)
        if (cache_[k].outline == outline) return cache_[k].rasters;
    // Bounded: a few outlines per part (grow steps try a size, then come back to the last good
    // one).
    const size_t cap = 6 * model.design().parts.size() + 8;
    if (cache_.size() >= cap)
        cache_.erase(cache_.begin(), cache_.begin() + long(cache_.size() - cap + 1));
    cache_.push_back({outline, rasterize_orientations(outline, params.pixel, params.orientations)});
    return cache_.back().rasters;
}

const std::vector<PartRasters>& Explorer::rasters(const std::vector<double>& x) {
    std::vector<PartGeometry> g = model.evaluate(x);
    if (!rasters_.empty() && same_geometry(g, geometry_)) return rasters_;
    // Joints follow the design: the tabs and slots of X's shared edges (thesis 2.2.4).
    JointParams jp = params.joints;
    jp.grid = params.pixel;
    joints_ = add_joints(g, model.design().thickness, jp);
    geometry_ = std::move(g);
    rasters_.resize(geometry_.size());
    packed_.resize(geometry_.size());
    for (size_t i = 0; i < geometry_.size(); ++i) {
        Paths packed =
            params.kerf > 0 ? cut_paths(joints_.outlines[i], params.kerf) : joints_.outlines[i];
        if (!rasters_[i].orientations.empty() && packed == packed_[i]) continue;
        rasters_[i] = rasterized(packed);
        packed_[i] = std::move(packed);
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
