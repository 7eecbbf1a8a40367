// The print PrusaSlicer 2.5 makes of public meshes (issue 22): the shared meshes and PrusaSlicer's
// own test meshes (tests/slicer/data), sliced at layer_height 0.2, perimeters 2, fill_density 20 %.
// PrusaSlicer's figures were read from its G-code by bench/compare_prusaslicer.sh (RECORD=) into
// tests/slicer/data/reference_prusaslicer.json; this test needs no PrusaSlicer. Every mesh must
// give the same filament within 3 %, the same print-time estimate within 5 % and, per ;TYPE:
// group (perimeters, solid, top solid, bridge infill), the same filament within 10 % or within
// 0.5 % of the mesh's filament (tiny roles); a rule tuned on one mesh fails on the others. The
// figures that differ for a reason are listed under "explained" with their tolerance (relative,
// or "mm") and why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "core/mesh_io.h"
#include "slicer/gcode_program.h"
#include "slicer/settings.h"
#include "slicer/slice_pipeline.h"

namespace fab::slicer {
namespace {

const std::string kRoot = FABSYNTH_SOURCE_DIR;

// PrusaSlicer's ;TYPE: names by the groups bench/gcode_roles.py compares.
std::string group_of(const std::string& type) {
    if (type == "External perimeter" || type == "Perimeter" || type == "Overhang perimeter")
        return "perimeter";
    if (type == "Solid infill") return "solid";
    if (type == "Top solid infill") return "top";
    if (type == "Bridge infill") return "bridge";
    if (type == "Internal infill") return "sparse";
    return "other";
}

struct Figures {
    double filament = 0, time_s = 0;
    std::map<std::string, double> roles;
};

Figures slice_like_prusaslicer(const std::string& path, bool center) {
    SettingsLoader l;
    l.set("layer_height", "0.2");
    l.set("perimeters", "2");
    l.set("fill_density", "20%");
    SliceOptions o;
    o.center = center;
    o.support_points = false;
    o.date_time = "2024-01-01 at 00:00:00 UTC";
    SliceResult r = slice(read_model(path), l.settings, o);
    GcodeProgram g = parse_gcode(r.gcode);
    Figures f;
    for (double mm : r.figures.filament_mm) f.filament += mm;
    f.time_s = r.figures.print_time_s;
    for (const GcodeSegment& s : g.segments)
        if (s.extrude && s.e > 0) f.roles[group_of(s.type)] += s.e;
    return f;
}

// The allowed difference of `what` on `mesh` (relative: "tolerance", or in mm: "mm"): the
// default or the explained one.
double tolerance(const Json& explained, const std::string& mesh, const std::string& what,
                 double fallback, const char* key = "tolerance") {
    Json m = member_or(explained, mesh.c_str(), Json::object());
    Json e = member_or(m, what.c_str(), Json());
    return e.is_object() ? e.value(key, fallback) : fallback;
}

const Json& reference() {
    static const Json ref = read_json_file(kRoot + "/tests/slicer/data/reference_prusaslicer.json");
    return ref;
}

// One test per mesh (CTest runs them side by side).
class PrusaSlicerReference : public ::testing::TestWithParam<std::string> {};

TEST_P(PrusaSlicerReference, FilamentRolesAndTime) {
    const Json& explained = reference()["explained"];
    const std::string name = GetParam();
    const Json& ps = reference()["meshes"][name];
    {
        const std::string path = kRoot + "/" + ps["path"].get<std::string>();
        const bool is_3mf = path.size() > 4 && path.substr(path.size() - 4) == ".3mf";
        const Figures ours = slice_like_prusaslicer(path, !is_3mf);
        const double fil = ps["filament_mm"].get<double>();
        EXPECT_NEAR(ours.filament / fil, 1.0, tolerance(explained, name, "filament", 0.03));
        EXPECT_NEAR(ours.time_s / ps["time_s"].get<double>(), 1.0,
                    tolerance(explained, name, "time", 0.05));
        for (const char* g : {"perimeter", "solid", "top", "bridge"}) {
            const double theirs = ps["roles"][g].get<double>();
            const double mine = ours.roles.count(g) ? ours.roles.at(g) : 0.0;
            const double tol = tolerance(explained, name, g, 0.10);
            const double allowed_mm = std::max(0.005 * fil, tolerance(explained, name, g, 0, "mm"));
            EXPECT_TRUE(std::abs(mine - theirs) <= tol * theirs ||
                        std::abs(mine - theirs) <= allowed_mm)
                << g << ": ours " << mine << " mm, PrusaSlicer " << theirs << " mm";
        }
    }
}

std::vector<std::string> mesh_names() {
    std::vector<std::string> out;
    for (const auto& [name, ps] : reference()["meshes"].items()) out.push_back(name);
    return out;
}

TEST(PrusaSlicerReferenceSet, CoversTheSharedMeshesAndPrusaSlicersTestMeshes) {
    EXPECT_GE(mesh_names().size(), 13u);  // 9 shared meshes + 4 from PrusaSlicer's test suite
}

INSTANTIATE_TEST_SUITE_P(Meshes, PrusaSlicerReference, ::testing::ValuesIn(mesh_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                             std::string n = i.param;
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

}  // namespace
}  // namespace fab::slicer
