// Print settings with PrusaSlicer 2.5's key names, meanings and CLI defaults, declared once in
// a table (settings.cpp: name, type, default, range, help) and parsed once into this typed
// struct. Stages read fields, never strings. Per-extruder keys ("0.4,0.4") are vectors; use
// per_extruder(v, e) to read the value of extruder e (the last value repeats).
#pragma once
#include <string>
#include <vector>

#include "core/vec.h"

namespace fab::slicer {

// "0.45" or "110%": a percentage is of a base that depends on the key (PrusaSlicer's meaning).
struct FloatOrPercent {
    double value = 0;
    bool percent = false;
    double of(double base) const { return percent ? value * base / 100.0 : value; }
};

enum class FillPattern {
    Rectilinear,
    Grid,
    Triangles,
    Stars,
    Honeycomb,
    Line,
    Monotonic,
    Concentric
};
// hidden / occlusion: Clean Color's planner places seams in concave corners (thesis 1.6) / where
// ambient occlusion hides them; the plain ordering treats both as aligned.
enum class SeamPosition { Aligned, Nearest, Rear, Random, Hidden, Occlusion };
enum class GcodeFlavor {
    RepRap,
    RepRapFirmware,
    Marlin,
    Marlin2,
    Klipper,
    Sailfish,
    MakerWare,
    Repetier,
    Smoothie,
    NoExtrusion
};
enum class ToolOffsetMode { Software, Firmware };
// A Clean Color stage switch: auto follows clean_color.
enum class StageSwitch { Off, On, Auto };
// cc_ordering (thesis 1.4.3): the fixed inclusion post-order, the nearest allowed path, or both.
enum class CcOrdering { Tree, Nearest, Best };

struct PrintSettings {
    // layers and shells
    double layer_height = 0.3;
    FloatOrPercent first_layer_height{0.35, false};  // % of layer_height
    int perimeters = 3;
    int top_solid_layers = 3;
    int bottom_solid_layers = 3;
    double fill_density = 0.20;  // fraction 0..1 (written "20%")
    FillPattern fill_pattern = FillPattern::Stars;
    FillPattern top_fill_pattern = FillPattern::Monotonic;
    FillPattern bottom_fill_pattern = FillPattern::Monotonic;
    double fill_angle = 45;                   // degrees
    double bridge_angle = 0;                  // degrees, 0 = automatic
    FloatOrPercent infill_overlap{25, true};  // % of the perimeter extrusion width
    double solid_infill_below_area = 70;      // mm^2: smaller sparse areas are made solid
    bool thin_walls = true;
    bool extra_perimeters = true;  // more loops where the layer above rests on the infill
    bool overhangs = true;  // perimeters over air as ;TYPE:Overhang perimeter (bridge flow/speed)
    bool gap_fill_enabled = true;
    bool external_perimeters_first = false;
    bool infill_first = false;
    double slice_closing_radius = 0.049;   // mm
    double xy_size_compensation = 0;       // mm
    double elefant_foot_compensation = 0;  // mm

    // extrusion widths (0 = automatic, PrusaSlicer's Flow::auto_extrusion_width)
    FloatOrPercent extrusion_width{0, false};
    FloatOrPercent first_layer_extrusion_width{200, true};  // % of the first layer height
    FloatOrPercent perimeter_extrusion_width{0, false};
    FloatOrPercent external_perimeter_extrusion_width{0, false};
    FloatOrPercent infill_extrusion_width{0, false};
    FloatOrPercent solid_infill_extrusion_width{0, false};
    FloatOrPercent top_infill_extrusion_width{0, false};
    FloatOrPercent support_material_extrusion_width{0, false};

    // extruders (per extruder)
    std::vector<double> nozzle_diameter{0.4};
    std::vector<double> filament_diameter{1.75};
    std::vector<double> extrusion_multiplier{1.0};
    std::vector<double> filament_density{0};  // g/cm^3
    std::vector<Vec2> extruder_offset{{0, 0}};
    std::vector<double> temperature{200};
    std::vector<double> first_layer_temperature{200};
    std::vector<double> bed_temperature{0};
    std::vector<double> first_layer_bed_temperature{0};
    std::vector<double> retract_length{2};
    std::vector<double> retract_speed{40};
    std::vector<double> deretract_speed{0};  // 0 = retract_speed
    std::vector<double> retract_lift{0};
    std::vector<double> retract_length_toolchange{10};
    std::vector<double> retract_before_travel{2};
    std::vector<double> retract_restart_extra{0};
    std::vector<double> retract_layer_change{0};                 // bools as 0/1
    ToolOffsetMode tool_offset_mode = ToolOffsetMode::Software;  // fabsynth key

    // printer
    std::vector<Vec2> bed_shape{{0, 0}, {200, 0}, {200, 200}, {0, 200}};
    double max_print_height = 200;
    double z_offset = 0;
    GcodeFlavor gcode_flavor = GcodeFlavor::RepRap;
    bool use_relative_e_distances = false;
    bool gcode_label_objects = false;
    bool gcode_comments = false;
    std::string start_gcode = "G28 ; home all axes\nG1 Z5 F5000 ; lift nozzle\n";
    std::string end_gcode =
        "M104 S0 ; turn off temperature\nG28 X0  ; home X axis\nM84     ; disable motors\n";
    std::string before_layer_gcode;
    std::string layer_gcode;
    std::string toolchange_gcode;

    // speeds (mm/s); percentages as PrusaSlicer defines their bases
    double perimeter_speed = 60;
    FloatOrPercent external_perimeter_speed{50, true};  // % of perimeter_speed
    FloatOrPercent small_perimeter_speed{15, false};    // % of perimeter_speed
    double infill_speed = 80;
    FloatOrPercent solid_infill_speed{20, false};      // % of infill_speed
    FloatOrPercent top_solid_infill_speed{15, false};  // % of solid_infill_speed
    double bridge_speed = 60;
    double gap_fill_speed = 20;
    double support_material_speed = 60;
    double travel_speed = 130;
    double travel_speed_z = 0;
    FloatOrPercent first_layer_speed{30, false};  // % of each speed

    // machine limits used by the time estimate
    double max_acceleration_extruding = 1500;  // machine_max_acceleration_extruding
    double max_acceleration_travel = 1500;     // machine_max_acceleration_travel
    double max_acceleration_x = 9000, max_acceleration_y = 9000, max_acceleration_z = 500;
    double max_feedrate_x = 500, max_feedrate_y = 500, max_feedrate_z = 12, max_feedrate_e = 120;
    double max_jerk_x = 10, max_jerk_y = 10, max_jerk_z = 0.2, max_jerk_e = 2.5;
    double max_acceleration_e = 10000, max_acceleration_retracting = 1500;

    // skirt, brim, seams, travel
    int skirts = 1;
    double skirt_distance = 6;
    int skirt_height = 1;
    double min_skirt_length = 0;
    double brim_width = 0;
    SeamPosition seam_position = SeamPosition::Aligned;
    bool avoid_crossing_perimeters = false;

    // support material
    bool support_material = false;
    bool support_material_auto = true;
    double support_material_spacing = 2.5;
    double support_material_contact_distance = 0.2;
    double support_material_angle = 0;
    FloatOrPercent support_material_xy_spacing{50, true};        // % of external perimeter width
    int support_material_extruder = 1;                           // 1-based, 0 = current
    int support_material_interface_layers = 3;                   // dense layers under the contact
    int support_material_bottom_interface_layers = -1;           // on the object; -1 = as the top
    double support_material_interface_spacing = 0;               // 0 = solid
    int support_material_interface_extruder = 1;                 // 1-based, 0 = current
    FloatOrPercent support_material_interface_speed{100, true};  // % of support_material_speed

    // cooling (fan commands)
    bool cooling = true;
    int disable_fan_first_layers = 3;
    bool fan_always_on = false;
    double max_fan_speed = 100;

    // Clean Color (thesis chapter 1, fabsynth keys): stages of the same chain, see
    // cleancolor/clean_color.h. Each stage switch is on with clean_color unless set to 0.
    bool clean_color = false;
    StageSwitch azimuth_optimization = StageSwitch::Auto;
    double azimuth_step = 10;  // degrees
    StageSwitch rampart = StageSwitch::Auto;
    double rampart_gap = 2, rampart_spacing = 4, rampart_speed = 120;  // mm, mm, mm/s
    StageSwitch inclusion_ordering = StageSwitch::Auto;
    StageSwitch group_extruders = StageSwitch::Auto;  // auto: with cc_ordering tree or best
    CcOrdering cc_ordering = CcOrdering::Nearest;
    bool rampart_discount_penalty = false;
    bool printed_penalty = true;
    double future_penalty = 0;
    bool seam_relative = true;
    double loop_link_radius = 30, open_link_radius = 5;  // mm
    StageSwitch travel_planner = StageSwitch::Auto;
    double planner_resolution = 0.2;  // mm
    double go_around = 4;             // nozzle widths
    double entry_slack = 5;           // mm
    double travel_weight = 1, mismatch_penalty = 20, seam_weight = 100;
    StageSwitch refill = StageSwitch::Auto;
    double refill_volume = 2, refill_extrusion_speed = 2, refill_max_speed = 120;
    int refill_skip_layers = 2;
    double refill_max_width = 1;
    int ao_rays = 32;
    double ao_cell = 1;
};

// A stage switch resolved against clean_color.
inline bool stage_on(StageSwitch x, bool clean_color) {
    return x == StageSwitch::On || (x == StageSwitch::Auto && clean_color);
}

template <class T>
T per_extruder(const std::vector<T>& v, int extruder) {
    if (v.empty()) return T{};
    return v[size_t(extruder) < v.size() ? size_t(extruder) : v.size() - 1];
}

enum class SettingType { Float, FloatOrPercent, Percent, Int, Bool, String, Enum, Floats, Points };

// One row of the schema (the table is in settings.cpp).
struct SettingInfo {
    const char* name;
    SettingType type;
    const char* default_text;  // as PrusaSlicer writes it in the G-code footer
    double min, max;           // numeric range (per value), ignored for strings
    const char* enum_values;   // "a|b|c" for enums
    const char* help;
};
const std::vector<SettingInfo>& setting_table();

// Parsing: a set of key=value strings (--set, .ini lines, JSON members) applied in order.
// Bad values throw InputError(file, "key 'x': ..."); unknown keys are collected (warn once).
struct SettingsLoader {
    PrintSettings settings;
    std::vector<std::string> unknown_keys;
    std::vector<std::string> warnings;  // e.g. an unsupported fill pattern replaced
    void set(const std::string& key, const std::string& value, const std::string& file = "");
    void load_ini(const std::string& path);   // PrusaSlicer config bundle / exported .ini
    void load_json(const std::string& path);  // {"key": value, ...}
    void load(const std::string& path);       // by extension
};
PrintSettings default_settings();

// The value of a key in the text form PrusaSlicer writes ("0.3", "20%", "0x0,200x0").
std::string format_setting(const PrintSettings& s, const SettingInfo& info);

}  // namespace fab::slicer
