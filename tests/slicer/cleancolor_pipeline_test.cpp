// Clean Color end to end on the bundled two-colour examples: the G-code is read back and
// measured by the same analysis as any other slicer's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "core/error.h"
#include "core/mesh_io.h"
#include "slicer/cleancolor/clean_color.h"
#include "slicer/cleancolor/clean_color_settings.h"

using namespace fab;
using namespace fab::cleancolor;

namespace {

Model two_colour(const std::string& name) {
    Model m;
    for (int k = 0; k < 2; ++k) {
        std::string path = std::string(FABSYNTH_SOURCE_DIR) + "/examples/slice/cc_" + name +
                           (k == 0 ? "_a.stl" : "_b.stl");
        Model part = read_model(path);
        for (Volume& v : part.volumes) {
            v.extruder = k + 1;
            m.volumes.push_back(v);
        }
    }
    return m;
}

slicer::PrintSettings settings() {
    slicer::SettingsLoader l;
    l.set("extruder_offset", "0x0,33x0");
    l.set("layer_height", "0.2");
    l.set("first_layer_height", "0.2");
    return l.settings;
}

// The ooze of the same model sliced without Clean Color, nozzles 33 mm apart as in settings().
OozeReport plain_ooze(const Model& m, const slicer::PrintSettings& s) {
    OozeParams op;
    op.offsets = {{0, 0}, {33, 0}};
    return analyze_ooze(parse_gcode(slicer::slice(m, s).gcode), op);
}

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST(CleanColorPipeline, RoseWithEveryStage) {
    const Model m = two_colour("rose");
    const slicer::PrintSettings s = settings();
    CleanColorParams p = CleanColorParams::all_on();
    p.nav.resolution = 0.1;  // keeps the test fast; the metrics match 0.05 on this model
    CleanColorFigures f;
    slicer::SliceResult r = slice_clean_color(m, s, {}, p, f);
    const int layers = r.figures.layers;
    ASSERT_GT(layers, 50);
    // Two rampart walls on every layer, refills only from layer skip_layers on.
    EXPECT_EQ(count(r.gcode, ";LAYER_CHANGE"), layers);
    EXPECT_GE(count(r.gcode, ";TYPE:Rampart"), layers);
    EXPECT_GT(count(r.gcode, ";TYPE:Refill"), 0);
    const size_t first_refill = r.gcode.find(";TYPE:Refill");
    size_t layer_starts = 0;
    for (size_t at = r.gcode.find(";LAYER_CHANGE"); at < first_refill;
         at = r.gcode.find(";LAYER_CHANGE", at + 1))
        ++layer_starts;
    EXPECT_GT(layer_starts, size_t(p.refill_params.skip_layers));
    // Every refill bead within max_width (the writer derives E from that width).
    double widest = 0;
    for (size_t at = r.gcode.find(";TYPE:Refill"); at != std::string::npos;
         at = r.gcode.find(";TYPE:Refill", at + 1)) {
        const size_t w = r.gcode.find(";WIDTH:", at);
        const size_t next = r.gcode.find(";TYPE:", at + 1);
        if (w < next) widest = std::max(widest, std::stod(r.gcode.substr(w + 7, 12)));
    }
    EXPECT_GT(widest, 0.1);
    EXPECT_LE(widest, p.refill_params.max_width + 1e-3);
    EXPECT_EQ(f.planner_fallbacks, 0);
    ASSERT_EQ(f.rampart_filament_mm.size(), 2u);
    EXPECT_GT(f.rampart_filament_mm[0], 0);
    EXPECT_GT(f.rampart_filament_mm[1], 0);

    // The same model without Clean Color oozes more while travelling (the rose fits inside the
    // spacing: all its defects are Case 1).
    const OozeReport base = plain_ooze(m, s);
    EXPECT_GT(base.ooze_travel_mm, 5);
    EXPECT_LT(f.ooze.ooze_travel_mm, 0.6 * base.ooze_travel_mm);
}

TEST(CleanColorPipeline, AzimuthNeverIncreasesCase2Ooze) {
    const Model m = two_colour("slabs");
    const slicer::PrintSettings s = settings();
    CleanColorParams p;
    p.azimuth = true;
    CleanColorFigures f;
    slicer::SliceResult turned = slice_clean_color(m, s, {}, p, f);
    EXPECT_LE(f.interference_best_mm3, f.interference_at_zero_mm3);
    const OozeReport at_zero = plain_ooze(m, s);
    EXPECT_LE(f.ooze.ooze_print_mm, at_zero.ooze_print_mm);
}

TEST(CleanColorPipeline, AzimuthTurnsBarsLongerThanTheSpacing) {
    // Two 60 mm bars along X, 33 mm between the nozzles: at 0° the idle nozzle's ghost of each
    // bar lies over the bar itself (27 mm of overlap, the other colour for that nozzle). Turned
    // by 20° or more the bar's chord along X (8 mm / sin Θ) is shorter than the spacing.
    const Model m = two_colour("bars");
    const slicer::PrintSettings s = settings();
    CleanColorParams p;
    p.azimuth = true;
    CleanColorFigures f;
    slicer::SliceResult turned = slice_clean_color(m, s, {}, p, f);
    EXPECT_EQ(f.azimuth_deg, 20);  // the first 10° step clear of the ghost (ties keep the smaller)
    // (A + 33x) ∩ A plus (B - 33x) ∩ B: 2 × 27 × 8 mm² over the 5 mm height.
    EXPECT_NEAR(f.interference_at_zero_mm3, 2 * 27 * 8 * 5, 0.05 * 2160);
    EXPECT_EQ(f.interference_best_mm3, 0);
    const OozeReport at_zero = plain_ooze(m, s);
    EXPECT_GT(at_zero.ooze_print_mm, 1000);  // Case 2 at 0°: metres of idle nozzle over a bar
    EXPECT_LT(f.ooze.ooze_print_mm, 0.01 * at_zero.ooze_print_mm);
}

TEST(CleanColorSettings, OrderingModeAndColourGrouping) {
    CleanColorParams p;
    EXPECT_EQ(p.order_mode, OrderMode::Nearest);
    EXPECT_FALSE(p.grouped());  // auto: the free order mixes colours
    EXPECT_TRUE(apply_clean_color_setting(p, "cc_ordering", "tree"));
    EXPECT_EQ(p.order_mode, OrderMode::Tree);
    EXPECT_TRUE(p.grouped());  // auto: the tree order prints one colour after the other
    EXPECT_TRUE(apply_clean_color_setting(p, "group_extruders", "0"));
    EXPECT_FALSE(p.grouped());
    EXPECT_TRUE(apply_clean_color_setting(p, "cc_ordering", "best"));
    EXPECT_EQ(p.order_mode, OrderMode::Best);
    EXPECT_THROW(apply_clean_color_setting(p, "cc_ordering", "random"), InputError);
    EXPECT_TRUE(apply_clean_color_setting(p, "open_link_radius", "0"));
    EXPECT_EQ(p.nav.open_link_radius, 0);
    EXPECT_EQ(p.nav.loop_link_radius, 30);
    EXPECT_TRUE(apply_clean_color_setting(p, "loop_link_radius", "0"));
    EXPECT_EQ(p.nav.loop_link_radius, 0);
    EXPECT_THROW(apply_clean_color_setting(p, "loop_link_radius", "-1"), InputError);
    EXPECT_TRUE(p.nav.printed_only);
    EXPECT_TRUE(apply_clean_color_setting(p, "printed_penalty", "0"));
    EXPECT_FALSE(p.nav.printed_only);
    EXPECT_TRUE(apply_clean_color_setting(p, "future_penalty", "0.5"));
    EXPECT_EQ(p.nav.future_weight, 0.5);
    try {
        apply_clean_color_setting(p, "future_penalty", "2");
        ADD_FAILURE() << "future_penalty=2 accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("expected a number in [0, 1], got '2'"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_TRUE(p.nav.seam_relative);
    EXPECT_TRUE(apply_clean_color_setting(p, "seam_relative", "0"));
    EXPECT_FALSE(p.nav.seam_relative);
}
