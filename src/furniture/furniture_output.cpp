#include "furniture/furniture_output.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh_io.h"
#include "furniture/docking.h"
#include "furniture/model_export.h"
#include "furniture/occupancy.h"
#include "furniture/orderings.h"
#include "furniture/slide.h"

namespace fab::furniture {

std::vector<Board> to_pixels(const std::vector<BoardMm>& boards, double pixel) {
    std::vector<Board> b;
    for (const BoardMm& m : boards)
        b.push_back({int(std::floor(m.w / pixel + 1e-9)), int(std::floor(m.h / pixel + 1e-9))});
    return b;
}

void check_parts_fit(const Design& d, const std::vector<BoardMm>& boards, double pixel) {
    DesignModel model(d);
    std::vector<PartGeometry> g = model.evaluate(model.initial());
    std::vector<Board> px = to_pixels(boards, pixel);
    for (size_t i = 0; i < g.size(); ++i) {
        // The box first: a part far larger than every board is not rasterised at all.
        const Vec2 size = g[i].box.size();
        bool fits = false;
        for (const BoardMm& b : boards)
            fits = fits || (size.x <= b.w + pixel && size.y <= b.h + pixel) ||
                   (size.y <= b.w + pixel && size.x <= b.h + pixel);
        if (fits) {
            RasterPart r = rasterize_part(g[i].outline, pixel, 0);
            fits = false;
            for (const Board& b : px)
                fits = fits || (r.w <= b.w && r.h <= b.h) || (r.h <= b.w && r.w <= b.h);
        }
        if (!fits) {
            char buf[160];
            std::snprintf(buf, sizeof buf,
                          "part '%s' (%.6g x %.6g mm) fits on no board in any orientation",
                          d.parts[i].name.c_str(), g[i].box.size().x, g[i].box.size().y);
            throw InputError(d.file, buf);
        }
    }
}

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

FinalPlan final_plan(const Design& d, const std::vector<BoardMm>& boards, const Suggestion& s,
                     const OutputOptions& o) {
    FinalPlan fp;
    DesignModel model(d);
    ExplorationParams ep;
    ep.pixel = o.pixel;
    ep.joints.kind = o.joints;
    ep.kerf = o.kerf;
    std::vector<Board> px = to_pixels(boards, o.pixel);
    Explorer ex(model, px, ep, s.order, Rng(7));
    // The same parts as cut, rasterised the same way, as MinWastage packed them.
    const std::vector<PartRasters>& rasters = ex.rasters(s.x);
    fp.joints = ex.joints();
    fp.geometry = ex.geometry();
    std::vector<std::string> names;
    std::vector<Paths> outlines;
    for (size_t i = 0; i < fp.geometry.size(); ++i) {
        fp.geometry[i].outline = fp.joints.outlines[i];
        fp.geometry[i].area = area(fp.joints.outlines[i]);
        names.push_back(d.parts[i].name);
        outlines.push_back(fp.joints.outlines[i]);
    }
    fp.layout = s.layout;
    if (!layout_fits(fp.layout, rasters, px)) {
        // Only when the suggestion was optimised for other joints or kerf: re-lay the parts.
        fp.layout = slide(s.layout, s.order, rasters, px);
        Layout docked = dock(rasters, s.order, px, ep.docking);
        if (!fp.layout.ok || (docked.ok && docked.wastage() < fp.layout.wastage()))
            fp.layout = docked;
        for (int attempt = 0; !fp.layout.ok && attempt < 8; ++attempt) {
            Rng rng(derive_seed(7, std::uint64_t(attempt)));
            fp.layout = explore_orderings(rasters, s.order, px, ep.docking, {}, rng).layout;
        }
        if (!fp.layout.ok)
            throw InputError(
                d.file,
                "the parts with their joints no longer fit on the boards (try --joints "
                "none or another --board)");
    }
    fp.placed = place_parts(names, outlines, rasters, fp.layout, o.pixel);
    for (size_t i = 0; i < fp.placed.size(); ++i) {
        const Placement& p = fp.layout.parts[i];
        const RasterPart& r = rasters[i].orientations[p.orientation];
        Paths marks = fp.joints.marks[i];
        if (!marks.empty())
            fp.placed[i].marks = translate(rotate(marks, deg2rad(r.rotation_deg)),
                                           placement_translation(r, o.pixel, p.x, p.y));
    }
    fp.usage = exact_usage(fp.placed, int(boards.size()));
    return fp;
}

Json write_suggestions(const Design& d, const std::vector<BoardMm>& boards,
                       const MinWastageResult& r, const std::string& outdir,
                       const OutputOptions& o) {
    Json rep;
    rep["design"] = d.name;
    rep["parts"] = d.parts.size();
    rep["boards"] = Json::array();
    for (const BoardMm& b : boards) rep["boards"].push_back({b.w, b.h});
    rep["thickness"] = d.thickness;
    rep["resolution"] = o.pixel;
    // Two baselines for the starting design, both packed as cut (with the same joints):
    // usage_before — the thesis's (Algorithm 2, line 1; Table 2.1's "before"): docked in the
    //   identity order;
    // usage_before_same_effort — stricter: given the same docking + ordering effort as one
    //   suggestion's lineage (G x T ExploreOrderings), so its gain is due to design changes only.
    const double after = r.suggestions.empty() ? r.initial.usage() : r.suggestions.front().usage();
    // When the identity order leaves parts off the boards there is no such layout: null.
    const bool identity_fits = r.usage_identity > 0;
    rep["identity_order_fits"] = identity_fits;
    rep["usage_before"] = identity_fits ? Json(r.usage_identity) : Json(nullptr);
    rep["usage_before_same_effort"] = r.initial.usage();
    rep["usage_after"] = after;
    rep["gain"] = identity_fits ? Json(after - r.usage_identity) : Json(nullptr);
    rep["gain_over_same_effort"] = after - r.initial.usage();
    rep["dockings"] = r.dockings;
    rep["slides"] = r.slides;
    rep["designs"] = Json::array();
    // Suggestions are written in parallel (each with its own design model: muparser is not
    // thread-safe); the report lists them in rank order.
    std::vector<Json> entries(r.suggestions.size());
    tbb::parallel_for(size_t(0), r.suggestions.size(), [&](size_t k) {
        DesignModel model(d);
        const Suggestion& s = r.suggestions[k];
        std::string tag = std::to_string(k + 1);
        Json params = Json::object();
        for (size_t i = 0; i < d.parameters.size(); ++i) params[d.parameters[i].name] = s.x[i];
        Json dj{{"design", d.name}, {"parameters", params}, {"usage", s.usage()}};
        Json cons = Json::array();
        bool all = true;
        std::vector<ConstraintValue> cv = model.constraints(s.x);
        for (size_t c = 0; c < cv.size(); ++c) {
            cons.push_back({{"constraint", d.constraints[c].text},
                            {"lhs_minus_rhs", cv[c].g},
                            {"satisfied", cv[c].satisfied()}});
            all = all && cv[c].satisfied();
        }
        dj["constraints"] = cons;
        dj["feasible"] = all && model.feasible(s.x);
        write_json_file(outdir + "/design_" + tag + ".json", dj);
        FinalPlan fp = final_plan(d, boards, s, o);
        PlanOptions po;
        po.kerf = o.kerf;
        write_file_atomic(outdir + "/cut_" + tag + ".svg", cutting_svg(fp.placed, boards, po));
        write_file_atomic(outdir + "/cut_" + tag + ".dxf", cutting_dxf(fp.placed, boards, po));
        write_obj(outdir + "/model_" + tag + ".obj", assembled_mesh(fp.geometry, d.thickness));
        write_png(outdir + "/preview_" + tag + ".png",
                  preview_image(fp.geometry, d.thickness, fp.placed, boards));
        Json parts = Json::array();
        for (const PlacedPart& p : fp.placed)
            parts.push_back({{"name", p.name}, {"board", p.board}, {"area_mm2", area(p.outline)}});
        entries[k] = {{"suggestion", k + 1},
                      {"parameters", params},
                      {"usage", s.usage()},
                      {"usage_with_joints", fp.usage},
                      {"feasible", dj["feasible"]},
                      {"finger_joints", fp.joints.finger_joints},
                      {"cross_halvings", fp.joints.cross_halvings},
                      {"dowel_joints", fp.joints.dowel_joints},
                      {"parts", parts}};
    });
    for (Json& e : entries) rep["designs"].push_back(std::move(e));
    return rep;
}

}  // namespace fab::furniture
