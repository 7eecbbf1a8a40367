#include "furniture/furniture_output.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh_io.h"
#include "furniture/docking.h"
#include "furniture/model_export.h"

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

Json write_suggestions(const Design& d, const std::vector<BoardMm>& boards,
                       const MinWastageResult& r, const std::string& outdir,
                       const OutputOptions& o) {
    Json rep;
    rep["design"] = d.name;
    rep["parts"] = d.parts.size();
    rep["boards"] = Json::array();
    for (const BoardMm& b : boards) rep["boards"].push_back({b.w, b.h});
    rep["thickness"] = d.thickness;
    // Two baselines for the starting design, both packed as cut (with the same joints):
    // usage_before — the thesis's (Algorithm 2, line 1; Table 2.1's "before"): docked in the
    //   identity order;
    // usage_before_same_effort — stricter: given the same docking + ordering effort as one
    //   suggestion's lineage (G x T ExploreOrderings), so its gain is due to design changes only.
    // After: the plan that is cut (exact areas over bounding areas, each board packed by
    // whichever engine used less); after_raster: the raster layout the search found for it.
    const double after =
        r.suggestions.empty() ? r.initial.usage() : r.suggestions.front().plan.usage;
    const double after_raster =
        r.suggestions.empty() ? r.initial.usage() : r.suggestions.front().usage();
    // When the identity order leaves parts off the boards there is no such layout: null.
    const bool identity_fits = r.usage_identity > 0;
    rep["identity_order_fits"] = identity_fits;
    rep["usage_before"] = identity_fits ? Json(r.usage_identity) : Json(nullptr);
    rep["usage_before_same_effort"] = r.initial.usage();
    rep["usage_after"] = after;
    rep["usage_after_raster"] = after_raster;
    rep["gain"] = identity_fits ? Json(after - r.usage_identity) : Json(nullptr);
    rep["gain_over_same_effort"] = after - r.initial.usage();
    rep["dockings"] = r.dockings;
    rep["slides"] = r.slides;
    rep["exploration_tasks"] = r.tasks;
    rep["boards_repacked_exactly"] = r.boards_repacked;
    rep["time_limit_hit"] = r.time_limit_hit;
    rep["stop"] = r.stop;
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
        Json dj{{"design", d.name}, {"parameters", params}, {"usage", s.plan.usage}};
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
        const FinalPlan& fp = s.plan;
        if (fp.empty()) throw std::logic_error("a suggestion without its finished plan");
        PlanOptions po;
        po.kerf = o.kerf;
        write_file_atomic(outdir + "/cut_" + tag + ".svg", cutting_svg(fp.placed, boards, po));
        write_file_atomic(outdir + "/cut_" + tag + ".dxf", cutting_dxf(fp.placed, boards, po));
        write_obj(outdir + "/model_" + tag + ".obj", assembled_mesh(fp.geometry, d.thickness));
        write_png(outdir + "/preview_" + tag + ".png",
                  preview_image(fp.geometry, d.thickness, fp.placed, boards));
        Json exact = Json::array();
        for (char e : fp.exact_boards) exact.push_back(e ? "exact" : "raster");
        Json parts = Json::array();
        for (const PlacedPart& p : fp.placed)
            parts.push_back({{"name", p.name}, {"board", p.board}, {"area_mm2", area(p.outline)}});
        entries[k] = {{"suggestion", k + 1},
                      {"parameters", params},
                      {"usage", s.usage()},
                      {"usage_with_joints", fp.usage},
                      {"board_engines", exact},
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
