#include "shelf/export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh_io.h"
#include "shelf/assembly.h"
#include "shelf/feasibility.h"
#include "shelf/plans.h"
#include "shelf/sag.h"
#include "shelf/shelf_json.h"
#include "shelf/synthesis.h"
#include "shelf/views.h"

namespace fab::shelf {
namespace {

Mesh box_mesh(const Box& b) {
    Mesh m;
    for (int k = 0; k < 8; ++k)
        m.vertices.push_back(
            {k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z});
    // Outward-facing triangles (counter-clockwise seen from outside).
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

}  // namespace

Model shelf_model(const Shelf& s) {
    Model model;
    for (const Plank& p : s.planks)
        model.volumes.push_back(
            {"plank " + std::to_string(p.id), 1, box_mesh(plank_box(p, s.plank))});
    return model;
}

std::string shelf_obj(const Shelf& s) {
    std::string out = "# fabsynth shelf: one object per plank, mm\n";
    char buf[160];
    int base = 1;
    for (const Plank& p : s.planks) {
        Mesh m = box_mesh(plank_box(p, s.plank));
        out += "o plank_" + std::to_string(p.id) + "\n";
        for (const Vec3& v : m.vertices) {
            std::snprintf(buf, sizeof buf, "v %.4f %.4f %.4f\n", v.x, v.y, v.z);
            out += buf;
        }
        for (const auto& t : m.triangles) {
            std::snprintf(buf, sizeof buf, "f %d %d %d\n", t[0] + base, t[1] + base, t[2] + base);
            out += buf;
        }
        base += 8;
    }
    return out;
}

Json shelf_figures(const Shelf& s, const CutList& cuts) {
    Assessment a = assess(s);
    Json f;
    f["planks"] = s.planks.size();
    f["wood_length_mm"] = std::round(wood_length(s) * 10) / 10;
    f["stable"] = a.stable;
    f["margin_mm"] = std::round(a.margin * 10) / 10;
    f["supported_boxes"] = a.supported;
    f["boxes"] = s.items.size();
    f["collisions"] = a.collisions;
    f["connected"] = a.connected;
    f["stock_planks"] = cuts.bars.size();
    f["cutlist_optimal"] = cuts.optimal;
    f["waste_percent"] = std::round(cuts.waste_percent() * 10) / 10;
    f["material"] = material_json(s.material);
    f["sag"] = sag_json(check_sag(s, s.material));
    f["assembly"] = assembly_json(s);
    return f;
}

Json write_shelf_outputs(const std::string& dir, const Shelf& s,
                         std::vector<std::string>& warnings) {
    std::filesystem::create_directories(dir);
    CutList cuts = shelf_cut_list(s);
    write_file_atomic(dir + "/shelf.json", shelf_to_json(s).dump(1) + "\n");
    write_file_atomic(dir + "/shelf.obj", shelf_obj(s));
    try {
        write_3mf(dir + "/shelf.3mf", shelf_model(s));
    } catch (const NotAvailable& e) {
        warnings.push_back(std::string("shelf.3mf skipped: ") + e.what());
    }
    write_png(dir + "/views.png", render_views(s));
    write_file_atomic(dir + "/cutlist.csv", cutlist_csv(cuts));
    write_file_atomic(dir + "/cutlist.svg", cutlist_svg(cuts));
    std::vector<PlanPage> plans = shelf_plans(s, cuts);
    for (size_t k = 0; k < plans.size(); ++k)
        write_file_atomic(dir + "/plans-" + std::to_string(k + 1) + ".svg", page_svg(plans[k]));
    write_file_atomic(dir + "/plans.pdf", plans_pdf(plans));
    return shelf_figures(s, cuts);
}

}  // namespace fab::shelf
