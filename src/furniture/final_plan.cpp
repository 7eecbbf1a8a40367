#include "furniture/final_plan.h"

#include <stdexcept>

#include "furniture/explorer.h"
#include "furniture/occupancy.h"

namespace fab::furniture {

namespace {

double exact_usage(const std::vector<PlacedPart>& placed, int boards) {
    std::vector<Bounds2> box(boards);
    double a = 0;
    for (const PlacedPart& p : placed) {
        box[p.board].add(bounds(p.outline));
        a += area(p.outline);
    }
    double total = 0;
    for (const Bounds2& b : box)
        if (!b.empty()) total += b.max.x * b.max.y;  // from the board's origin
    return total > 0 ? a / total : 0;
}

// Whether `l` places every part inside its board with no two parts' pixels overlapping.
bool layout_fits(const Layout& l, const std::vector<PartRasters>& rasters,
                 const std::vector<Board>& boards) {
    if (!l.ok || l.parts.size() != rasters.size()) return false;
    std::vector<Occupancy> occ;
    for (const Board& b : boards) occ.emplace_back(b.w, b.h);
    for (size_t i = 0; i < rasters.size(); ++i) {
        const Placement& p = l.parts[i];
        if (p.board < 0 || p.board >= int(boards.size()) || p.orientation < 0 ||
            p.orientation >= int(rasters[i].orientations.size()))
            return false;
        const RasterPart& r = rasters[i].orientations[p.orientation];
        if (!occ[p.board].inside(r, p.x, p.y) || occ[p.board].collides(r, p.x, p.y)) return false;
        occ[p.board].add(r, p.x, p.y);
    }
    return true;
}

}  // namespace

FinalPlan make_final_plan(const Design& d, const std::vector<Board>& boards,
                          const ExplorationParams& params, const std::vector<double>& x,
                          const std::vector<int>& order, const Layout& layout) {
    FinalPlan fp;
    DesignModel model(d);
    // The rasters depend on x and the parameters only (the random stream is not used).
    Explorer ex(model, boards, params, order, Rng(0));
    const std::vector<PartRasters>& rasters = ex.rasters(x);
    if (!layout_fits(layout, rasters, boards))
        throw std::logic_error(
            "a suggestion's layout does not hold the rasters it was optimised on");
    fp.joints = ex.joints();
    fp.geometry = ex.geometry();
    fp.layout = layout;
    std::vector<std::string> names;
    std::vector<Paths> outlines;
    for (size_t i = 0; i < fp.geometry.size(); ++i) {
        fp.geometry[i].outline = fp.joints.outlines[i];
        fp.geometry[i].area = area(fp.joints.outlines[i]);
        names.push_back(d.parts[i].name);
        outlines.push_back(fp.joints.outlines[i]);
    }
    fp.placed = place_parts(names, outlines, rasters, layout, params.pixel);
    for (size_t i = 0; i < fp.placed.size(); ++i) {
        const Placement& p = layout.parts[i];
        const RasterPart& r = rasters[i].orientations[p.orientation];
        const Paths& marks = fp.joints.marks[i];
        if (!marks.empty())
            fp.placed[i].marks = translate(rotate(marks, deg2rad(r.rotation_deg)),
                                           placement_translation(r, params.pixel, p.x, p.y));
    }
    fp.usage = exact_usage(fp.placed, int(boards.size()));
    return fp;
}

}  // namespace fab::furniture
