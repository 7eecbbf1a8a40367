// The settings schema: one row per key (PrusaSlicer 2.5's name, CLI default and meaning).
#include "slicer/settings.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <variant>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"

namespace fab::slicer {

namespace {

using PS = PrintSettings;
using Field = std::variant<double PS::*, FloatOrPercent PS::*, int PS::*, bool PS::*,
                           std::string PS::*, std::vector<double> PS::*, std::vector<Vec2> PS::*,
                           FillPattern PS::*, SeamPosition PS::*, GcodeFlavor PS::*,
                           ToolOffsetMode PS::*, StageSwitch PS::*, CcOrdering PS::*>;

struct Row {
    SettingInfo info;
    Field field;
};

constexpr double kBig = 1e9;
constexpr const char* kPatterns =
    "rectilinear|grid|triangles|stars|honeycomb|line|monotonic|concentric";
constexpr const char* kSwitch = "0|1|auto";
constexpr const char* kFlavors =
    "reprap|reprapfirmware|marlin|marlin2|klipper|sailfish|makerware|repetier|smoothie|no-"
    "extrusion";

using T = SettingType;
const std::vector<Row>& rows() {
    static const std::vector<Row> table = {
        {{"layer_height", T::Float, "0.3", 0.01, 10, nullptr, "Layer height (mm)"},
         &PS::layer_height},
        {{"first_layer_height", T::FloatOrPercent, "0.35", 0.01, 10, nullptr,
          "First layer height (mm or % of layer_height)"},
         &PS::first_layer_height},
        {{"perimeters", T::Int, "3", 0, 1000, nullptr, "Number of perimeters (shells)"},
         &PS::perimeters},
        {{"top_solid_layers", T::Int, "3", 0, 1000, nullptr, "Solid layers at the top"},
         &PS::top_solid_layers},
        {{"bottom_solid_layers", T::Int, "3", 0, 1000, nullptr, "Solid layers at the bottom"},
         &PS::bottom_solid_layers},
        {{"fill_density", T::Percent, "20%", 0, 100, nullptr, "Sparse infill density"},
         &PS::fill_density},
        {{"fill_pattern", T::Enum, "stars", 0, 0, kPatterns, "Sparse infill pattern"},
         &PS::fill_pattern},
        {{"top_fill_pattern", T::Enum, "monotonic", 0, 0, kPatterns, "Top solid infill pattern"},
         &PS::top_fill_pattern},
        {{"bottom_fill_pattern", T::Enum, "monotonic", 0, 0, kPatterns,
          "Bottom solid infill pattern"},
         &PS::bottom_fill_pattern},
        {{"fill_angle", T::Float, "45", -360, 360, nullptr, "Infill angle (degrees)"},
         &PS::fill_angle},
        {{"bridge_angle", T::Float, "0", -360, 360, nullptr, "Bridging angle (0 = automatic)"},
         &PS::bridge_angle},
        {{"infill_overlap", T::FloatOrPercent, "25%", 0, kBig, nullptr,
          "Infill/perimeter overlap (mm or % of perimeter width)"},
         &PS::infill_overlap},
        {{"solid_infill_below_area", T::Float, "70", 0, kBig, nullptr,
          "Sparse areas smaller than this (mm^2) are solid"},
         &PS::solid_infill_below_area},
        {{"thin_walls", T::Bool, "1", 0, 1, nullptr, "Detect walls thinner than two perimeters"},
         &PS::thin_walls},
        {{"extra_perimeters", T::Bool, "1", 0, 1, nullptr,
          "Add perimeters where the layer above would rest on infill"},
         &PS::extra_perimeters},
        {{"overhangs", T::Bool, "1", 0, 1, nullptr,
          "Print perimeters over air with bridge flow and bridge_speed"},
         &PS::overhangs},
        {{"gap_fill_enabled", T::Bool, "1", 0, 1, nullptr, "Fill gaps between perimeters"},
         &PS::gap_fill_enabled},
        {{"external_perimeters_first", T::Bool, "0", 0, 1, nullptr,
          "Print the external perimeter first"},
         &PS::external_perimeters_first},
        {{"infill_first", T::Bool, "0", 0, 1, nullptr, "Print infill before perimeters"},
         &PS::infill_first},
        {{"slice_closing_radius", T::Float, "0.049", 0, 10, nullptr,
          "Gaps smaller than twice this are closed (mm)"},
         &PS::slice_closing_radius},
        {{"xy_size_compensation", T::Float, "0", -10, 10, nullptr,
          "Grow (+) or shrink (-) every slice (mm)"},
         &PS::xy_size_compensation},
        {{"elefant_foot_compensation", T::Float, "0", 0, 10, nullptr,
          "Shrink the first layer (mm)"},
         &PS::elefant_foot_compensation},
        {{"extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr,
          "Default extrusion width (0 = auto, % of nozzle)"},
         &PS::extrusion_width},
        {{"first_layer_extrusion_width", T::FloatOrPercent, "200%", 0, kBig, nullptr,
          "First layer width (% of first layer height)"},
         &PS::first_layer_extrusion_width},
        {{"perimeter_extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr, "Perimeter width"},
         &PS::perimeter_extrusion_width},
        {{"external_perimeter_extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr,
          "External perimeter width"},
         &PS::external_perimeter_extrusion_width},
        {{"infill_extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr, "Infill width"},
         &PS::infill_extrusion_width},
        {{"solid_infill_extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr,
          "Solid infill width"},
         &PS::solid_infill_extrusion_width},
        {{"top_infill_extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr,
          "Top infill width"},
         &PS::top_infill_extrusion_width},
        {{"support_material_extrusion_width", T::FloatOrPercent, "0", 0, kBig, nullptr,
          "Support width"},
         &PS::support_material_extrusion_width},
        {{"nozzle_diameter", T::Floats, "0.4", 0.05, 5, nullptr,
          "Nozzle diameter per extruder (mm)"},
         &PS::nozzle_diameter},
        {{"filament_diameter", T::Floats, "1.75", 0.1, 10, nullptr,
          "Filament diameter per extruder (mm)"},
         &PS::filament_diameter},
        {{"extrusion_multiplier", T::Floats, "1", 0, 10, nullptr, "Flow multiplier per extruder"},
         &PS::extrusion_multiplier},
        {{"filament_density", T::Floats, "0", 0, 100, nullptr, "Filament density (g/cm^3)"},
         &PS::filament_density},
        {{"extruder_offset", T::Points, "0x0", -kBig, kBig, nullptr,
          "Offset of each extruder from extruder 1 (mm)"},
         &PS::extruder_offset},
        {{"temperature", T::Floats, "200", 0, 500, nullptr, "Nozzle temperature per extruder"},
         &PS::temperature},
        {{"first_layer_temperature", T::Floats, "200", 0, 500, nullptr,
          "First layer nozzle temperature"},
         &PS::first_layer_temperature},
        {{"bed_temperature", T::Floats, "0", 0, 300, nullptr, "Bed temperature"},
         &PS::bed_temperature},
        {{"first_layer_bed_temperature", T::Floats, "0", 0, 300, nullptr,
          "First layer bed temperature"},
         &PS::first_layer_bed_temperature},
        {{"retract_length", T::Floats, "2", 0, 1000, nullptr, "Retraction length (mm of filament)"},
         &PS::retract_length},
        {{"retract_speed", T::Floats, "40", 0.1, 1000, nullptr, "Retraction speed (mm/s)"},
         &PS::retract_speed},
        {{"deretract_speed", T::Floats, "0", 0, 1000, nullptr,
          "Deretraction speed (0 = retract_speed)"},
         &PS::deretract_speed},
        {{"retract_lift", T::Floats, "0", 0, 100, nullptr, "Z lift on retraction (mm)"},
         &PS::retract_lift},
        {{"retract_length_toolchange", T::Floats, "10", 0, 1000, nullptr,
          "Retraction before a tool change"},
         &PS::retract_length_toolchange},
        {{"retract_before_travel", T::Floats, "2", 0, 1000, nullptr,
          "Retract only on travels longer than this (mm)"},
         &PS::retract_before_travel},
        {{"retract_restart_extra", T::Floats, "0", -1000, 1000, nullptr,
          "Extra filament pushed after a retraction"},
         &PS::retract_restart_extra},
        {{"retract_layer_change", T::Floats, "0", 0, 1, nullptr, "Retract on layer change"},
         &PS::retract_layer_change},
        {{"tool_offset_mode", T::Enum, "software", 0, 0, "software|firmware",
          "Extruder offsets applied in the G-code (software) or by the firmware"},
         &PS::tool_offset_mode},
        {{"bed_shape", T::Points, "0x0,200x0,200x200,0x200", -kBig, kBig, nullptr,
          "Bed outline (mm)"},
         &PS::bed_shape},
        {{"max_print_height", T::Float, "200", 0, kBig, nullptr, "Maximum print height (mm)"},
         &PS::max_print_height},
        {{"z_offset", T::Float, "0", -100, 100, nullptr, "Added to every Z"}, &PS::z_offset},
        {{"gcode_flavor", T::Enum, "reprap", 0, 0, kFlavors, "G-code flavour"}, &PS::gcode_flavor},
        {{"use_relative_e_distances", T::Bool, "0", 0, 1, nullptr, "M83 relative E"},
         &PS::use_relative_e_distances},
        {{"gcode_label_objects", T::Bool, "0", 0, 1, nullptr,
          "Label objects (M486 / EXCLUDE_OBJECT)"},
         &PS::gcode_label_objects},
        {{"gcode_comments", T::Bool, "0", 0, 1, nullptr, "Verbose G-code comments"},
         &PS::gcode_comments},
        {{"start_gcode", T::String, "G28 ; home all axes\\nG1 Z5 F5000 ; lift nozzle\\n", 0, 0,
          nullptr, "Start G-code (placeholders [key])"},
         &PS::start_gcode},
        {{"end_gcode", T::String,
          "M104 S0 ; turn off temperature\\nG28 X0  ; home X axis\\nM84     ; disable motors\\n", 0,
          0, nullptr, "End G-code"},
         &PS::end_gcode},
        {{"before_layer_gcode", T::String, "", 0, 0, nullptr, "G-code before each layer change"},
         &PS::before_layer_gcode},
        {{"layer_gcode", T::String, "", 0, 0, nullptr, "G-code after each layer change"},
         &PS::layer_gcode},
        {{"toolchange_gcode", T::String, "", 0, 0, nullptr,
          "G-code at a tool change (empty: T[next_extruder])"},
         &PS::toolchange_gcode},
        {{"perimeter_speed", T::Float, "60", 0, 10000, nullptr, "Perimeter speed (mm/s)"},
         &PS::perimeter_speed},
        {{"external_perimeter_speed", T::FloatOrPercent, "50%", 0, 10000, nullptr,
          "External perimeter speed (% of perimeter_speed)"},
         &PS::external_perimeter_speed},
        {{"small_perimeter_speed", T::FloatOrPercent, "15", 0, 10000, nullptr,
          "Small perimeters (r <= 6.5 mm)"},
         &PS::small_perimeter_speed},
        {{"infill_speed", T::Float, "80", 0, 10000, nullptr, "Sparse infill speed"},
         &PS::infill_speed},
        {{"solid_infill_speed", T::FloatOrPercent, "20", 0, 10000, nullptr,
          "Solid infill speed (% of infill_speed)"},
         &PS::solid_infill_speed},
        {{"top_solid_infill_speed", T::FloatOrPercent, "15", 0, 10000, nullptr,
          "Top solid infill speed (% of solid)"},
         &PS::top_solid_infill_speed},
        {{"bridge_speed", T::Float, "60", 0, 10000, nullptr, "Bridge speed"}, &PS::bridge_speed},
        {{"gap_fill_speed", T::Float, "20", 0, 10000, nullptr, "Gap fill speed"},
         &PS::gap_fill_speed},
        {{"support_material_speed", T::Float, "60", 0, 10000, nullptr, "Support material speed"},
         &PS::support_material_speed},
        {{"travel_speed", T::Float, "130", 1, 10000, nullptr, "Travel speed"}, &PS::travel_speed},
        {{"travel_speed_z", T::Float, "0", 0, 10000, nullptr,
          "Z travel speed (0 = travel_speed limited by Z)"},
         &PS::travel_speed_z},
        {{"first_layer_speed", T::FloatOrPercent, "30", 0, 10000, nullptr,
          "First layer speed (mm/s or %)"},
         &PS::first_layer_speed},
        {{"machine_max_acceleration_extruding", T::Float, "1500", 1, 1e6, nullptr,
          "Acceleration while extruding (time estimate)"},
         &PS::max_acceleration_extruding},
        {{"machine_max_acceleration_travel", T::Float, "1500", 1, 1e6, nullptr,
          "Travel acceleration"},
         &PS::max_acceleration_travel},
        {{"machine_max_acceleration_x", T::Float, "9000", 1, 1e6, nullptr, "X acceleration"},
         &PS::max_acceleration_x},
        {{"machine_max_acceleration_y", T::Float, "9000", 1, 1e6, nullptr, "Y acceleration"},
         &PS::max_acceleration_y},
        {{"machine_max_acceleration_z", T::Float, "500", 1, 1e6, nullptr, "Z acceleration"},
         &PS::max_acceleration_z},
        {{"machine_max_feedrate_x", T::Float, "500", 1, 1e5, nullptr, "X feedrate limit (mm/s)"},
         &PS::max_feedrate_x},
        {{"machine_max_feedrate_y", T::Float, "500", 1, 1e5, nullptr, "Y feedrate limit"},
         &PS::max_feedrate_y},
        {{"machine_max_feedrate_z", T::Float, "12", 0.1, 1e5, nullptr, "Z feedrate limit"},
         &PS::max_feedrate_z},
        {{"machine_max_feedrate_e", T::Float, "120", 0.1, 1e5, nullptr, "E feedrate limit"},
         &PS::max_feedrate_e},
        {{"machine_max_jerk_x", T::Float, "10", 0, 1e4, nullptr, "X jerk (mm/s)"}, &PS::max_jerk_x},
        {{"machine_max_jerk_y", T::Float, "10", 0, 1e4, nullptr, "Y jerk (mm/s)"}, &PS::max_jerk_y},
        {{"machine_max_jerk_z", T::Float, "0.2", 0, 1e4, nullptr, "Z jerk (mm/s)"},
         &PS::max_jerk_z},
        {{"machine_max_jerk_e", T::Float, "2.5", 0, 1e4, nullptr, "E jerk (mm/s)"},
         &PS::max_jerk_e},
        {{"machine_max_acceleration_e", T::Float, "10000", 1, 1e6, nullptr, "E acceleration"},
         &PS::max_acceleration_e},
        {{"machine_max_acceleration_retracting", T::Float, "1500", 1, 1e6, nullptr,
          "Acceleration of retractions"},
         &PS::max_acceleration_retracting},
        {{"skirts", T::Int, "1", 0, 100, nullptr, "Skirt loops"}, &PS::skirts},
        {{"skirt_distance", T::Float, "6", 0, 1000, nullptr, "Skirt distance from the object (mm)"},
         &PS::skirt_distance},
        {{"skirt_height", T::Int, "1", 0, 10000, nullptr, "Skirt height (layers)"},
         &PS::skirt_height},
        {{"min_skirt_length", T::Float, "0", 0, kBig, nullptr,
          "Minimal filament for the skirt (mm)"},
         &PS::min_skirt_length},
        {{"brim_width", T::Float, "0", 0, 1000, nullptr, "Brim width (mm)"}, &PS::brim_width},
        {{"seam_position", T::Enum, "aligned", 0, 0, "aligned|nearest|rear|random|hidden|occlusion",
          "Where loops start; Clean Color's planner: hidden (concave corners, thesis 1.6, also "
          "for aligned/rear/random), occlusion (ambient occlusion) or nearest"},
         &PS::seam_position},
        {{"avoid_crossing_perimeters", T::Bool, "0", 0, 1, nullptr,
          "Route travels inside the slices"},
         &PS::avoid_crossing_perimeters},
        {{"support_material", T::Bool, "0", 0, 1, nullptr, "Generate support material"},
         &PS::support_material},
        {{"support_material_auto", T::Bool, "1", 0, 1, nullptr, "Automatic supports"},
         &PS::support_material_auto},
        {{"support_material_spacing", T::Float, "2.5", 0.1, 100, nullptr,
          "Support line spacing (mm)"},
         &PS::support_material_spacing},
        {{"support_material_contact_distance", T::Float, "0.2", 0, 10, nullptr,
          "Gap between support and object (mm)"},
         &PS::support_material_contact_distance},
        {{"support_material_angle", T::Float, "0", -360, 360, nullptr, "Support pattern angle"},
         &PS::support_material_angle},
        {{"support_material_xy_spacing", T::FloatOrPercent, "50%", 0, kBig, nullptr,
          "XY gap support/object (% of external perimeter width)"},
         &PS::support_material_xy_spacing},
        {{"support_material_extruder", T::Int, "1", 0, 64, nullptr,
          "Support extruder (0 = current)"},
         &PS::support_material_extruder},
        {{"support_material_interface_layers", T::Int, "3", 0, 1000, nullptr,
          "Dense interface layers between support and object"},
         &PS::support_material_interface_layers},
        {{"support_material_bottom_interface_layers", T::Int, "-1", -1, 1000, nullptr,
          "Dense layers where support rests on the object (-1 = as the top)"},
         &PS::support_material_bottom_interface_layers},
        {{"support_material_interface_spacing", T::Float, "0", 0, 100, nullptr,
          "Interface line spacing (mm, 0 = solid)"},
         &PS::support_material_interface_spacing},
        {{"support_material_interface_extruder", T::Int, "1", 0, 64, nullptr,
          "Support interface extruder (0 = current)"},
         &PS::support_material_interface_extruder},
        {{"support_material_interface_speed", T::FloatOrPercent, "100%", 0, kBig, nullptr,
          "Support interface speed (mm/s or % of support_material_speed)"},
         &PS::support_material_interface_speed},
        {{"cooling", T::Bool, "1", 0, 1, nullptr, "Enable the fan"}, &PS::cooling},
        {{"disable_fan_first_layers", T::Int, "3", 0, 1000, nullptr,
          "Fan off for the first layers"},
         &PS::disable_fan_first_layers},
        {{"fan_always_on", T::Bool, "0", 0, 1, nullptr, "Keep the fan on"}, &PS::fan_always_on},
        {{"max_fan_speed", T::Float, "100", 0, 100, nullptr, "Fan speed (%)"}, &PS::max_fan_speed},
        // Clean Color (thesis chapter 1): 0|1|auto switches follow clean_color when auto
        {{"clean_color", T::Bool, "0", 0, 1, nullptr,
          "All Clean Color stages (thesis ch. 1), each below may be set 0; --clean-color"},
         &PS::clean_color},
        {{"azimuth_optimization", T::Enum, "auto", 0, 0, kSwitch,
          "Turn the part about Z to minimise ghost interference (1.2)"},
         &PS::azimuth_optimization},
        {{"azimuth_step", T::Float, "10", 0.5, 180, nullptr, "Degrees between tested azimuths"},
         &PS::azimuth_step},
        {{"rampart", T::Enum, "auto", 0, 0, kSwitch,
          "Double wall around the part, printed first on every layer (1.3)"},
         &PS::rampart},
        {{"rampart_gap", T::Float, "2", 0.2, 50, nullptr, "Part (or brim) to the first wall (mm)"},
         &PS::rampart_gap},
        {{"rampart_spacing", T::Float, "4", 0.5, 50, nullptr, "Between the two walls (mm)"},
         &PS::rampart_spacing},
        {{"rampart_speed", T::Float, "120", 1, 1000, nullptr, "Rampart speed (mm/s)"},
         &PS::rampart_speed},
        {{"inclusion_ordering", T::Enum, "auto", 0, 0, kSwitch,
          "Inclusion-tree order of paths, inner first (1.4.3)"},
         &PS::inclusion_ordering},
        {{"group_extruders", T::Enum, "auto", 0, 0, kSwitch,
          "1: one colour after the other on each layer (as the inclusion tree allows); 0: "
          "mixed; auto: 1 with cc_ordering tree or best"},
         &PS::group_extruders},
        {{"cc_ordering", T::Enum, "nearest", 0, 0, "tree|nearest|best",
          "tree: fixed inclusion post-order (1.4.3) | nearest: the path the navigation reaches "
          "first, children before parents | best: both, the cheaper per layer"},
         &PS::cc_ordering},
        {{"rampart_discount_penalty", T::Bool, "0", 0, 1, nullptr,
          "The rampart edges' 10x discount applies to the ooze penalty too (thesis)"},
         &PS::rampart_discount_penalty},
        {{"printed_penalty", T::Bool, "1", 0, 1, nullptr,
          "Ooze penalty over printed beads (this layer so far, the layer below); 0: regions"},
         &PS::printed_penalty},
        {{"future_penalty", T::Float, "0", 0, 1, nullptr,
          "Share of the penalty over another colour's bead not printed yet (look-ahead)"},
         &PS::future_penalty},
        {{"seam_relative", T::Bool, "1", 0, 1, nullptr,
          "A seam costs what it adds over the loop's least visible point; 0: its visibility"},
         &PS::seam_relative},
        {{"loop_link_radius", T::Float, "30", 0, 1000, nullptr,
          "Infill ends link straight to loops this close (mm)"},
         &PS::loop_link_radius},
        {{"open_link_radius", T::Float, "5", 0, 50, nullptr,
          "Infill ends link straight to other infills' ends this close (mm)"},
         &PS::open_link_radius},
        {{"travel_planner", T::Enum, "auto", 0, 0, kSwitch,
          "Navigation-graph travels avoiding other colours (1.4.4)"},
         &PS::travel_planner},
        {{"planner_resolution", T::Float, "0.2", 0.01, 1, nullptr,
          "Cell of the navigation grid (mm)"},
         &PS::planner_resolution},
        {{"go_around", T::Float, "4", 0.5, 50, nullptr, "Go-around pathways (nozzle widths)"},
         &PS::go_around},
        {{"entry_slack", T::Float, "5", 0, 1000, nullptr,
          "A loop's other entries tried up to this much travel beyond the cheapest (mm)"},
         &PS::entry_slack},
        {{"travel_weight", T::Float, "1", 0, 1000, nullptr, "Wd: cost of 1 mm of travel"},
         &PS::travel_weight},
        {{"mismatch_penalty", T::Float, "20", 0, 1e6, nullptr,
          "Mi: cost of 1 mm of a nozzle over another colour (x visibility)"},
         &PS::mismatch_penalty},
        {{"seam_weight", T::Float, "100", 0, 1e6, nullptr, "Cost of a fully visible seam"},
         &PS::seam_weight},
        {{"refill", T::Enum, "auto", 0, 0, kSwitch,
          "Re-prime the idle nozzle while it circulates in the rampart (1.4.5)"},
         &PS::refill},
        {{"refill_volume", T::Float, "2", 0.01, 100, nullptr, "Pushed per refill (mm^3)"},
         &PS::refill_volume},
        {{"refill_extrusion_speed", T::Float, "2", 0.01, 100, nullptr,
          "Filament speed during refill (mm/s)"},
         &PS::refill_extrusion_speed},
        {{"refill_max_speed", T::Float, "120", 1, 1000, nullptr,
          "Cap of the refill travel speed (mm/s)"},
         &PS::refill_max_speed},
        {{"refill_skip_layers", T::Int, "2", 0, 1e6, nullptr, "No refill on the first layers"},
         &PS::refill_skip_layers},
        {{"refill_max_width", T::Float, "1", 0.1, 20, nullptr,
          "Widest refill bead on short channel pieces (mm)"},
         &PS::refill_max_width},
        {{"ao_rays", T::Int, "32", 1, 4096, nullptr, "Rays per sample of the ambient occlusion"},
         &PS::ao_rays},
        {{"ao_cell", T::Float, "1", 0.05, 100, nullptr, "Cell of the visibility grid (mm)"},
         &PS::ao_cell},
    };
    return table;
}

std::string fmt_double(double v) {
    if (std::abs(v) < 1e-12) v = 0;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

bool parse_double(std::string_view s, double& out) {
    while (!s.empty() && std::isspace((unsigned char)s.front())) s.remove_prefix(1);
    while (!s.empty() && std::isspace((unsigned char)s.back())) s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (c == sep) {
            out.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(cur);
    return out;
}

int enum_index(const char* values, const std::string& v) {
    auto names = split(values, '|');
    for (size_t k = 0; k < names.size(); ++k)
        if (names[k] == v) return int(k);
    return -1;
}

std::string unescape(std::string v) {
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    std::string out;
    for (size_t k = 0; k < v.size(); ++k) {
        if (v[k] == '\\' && k + 1 < v.size()) {
            char n = v[++k];
            out += n == 'n' ? '\n' : n == 't' ? '\t' : n;
        } else {
            out += v[k];
        }
    }
    return out;
}

std::string escape(const std::string& v) {
    std::string out;
    for (char c : v) {
        if (c == '\n')
            out += "\\n";
        else if (c == '\\')
            out += "\\\\";
        else
            out += c;
    }
    return out;
}

struct Parser {
    const SettingInfo& info;
    const std::string& file;

    [[noreturn]] void fail(const std::string& value, const std::string& why) const {
        throw InputError(file,
                         "setting '" + std::string(info.name) + "' = " + quote(value) + ": " + why);
    }
    double number(const std::string& v) const {
        double d;
        if (!parse_double(v, d)) fail(v, "expected a number");
        if (d < info.min || d > info.max)
            fail(v, "out of range [" + fmt_double(info.min) + ", " + fmt_double(info.max) + "]");
        return d;
    }
    FloatOrPercent float_or_percent(std::string v) const {
        FloatOrPercent f;
        while (!v.empty() && std::isspace((unsigned char)v.back())) v.pop_back();
        if (!v.empty() && v.back() == '%') {
            f.percent = true;
            v.pop_back();
        }
        double d;
        if (!parse_double(v, d) || d < 0) fail(v, "expected a non-negative number or percentage");
        // The table's range holds for millimetres; a percentage of a width or speed past
        // 1000 % is no print either (infill_overlap=1e308 was taken, issue 19, row 18).
        const double hi = f.percent ? std::min(1000.0, info.max * 100) : info.max;
        if (d < info.min || d > hi)
            fail(v, "out of range [" + fmt_double(info.min) + ", " + fmt_double(hi) +
                        (f.percent ? "%]" : "]"));
        f.value = d;
        return f;
    }
    std::vector<double> numbers(const std::string& v) const {
        std::vector<double> out;
        for (const std::string& part : split(v, ',')) out.push_back(number(part));
        return out;
    }
    std::vector<Vec2> points(const std::string& v) const {
        std::vector<Vec2> out;
        for (const std::string& part : split(v, ',')) {
            auto xy = split(part, 'x');
            double x, y;
            if (xy.size() != 2 || !parse_double(xy[0], x) || !parse_double(xy[1], y))
                fail(v, "expected points as XxY,XxY,...");
            if (x < info.min || x > info.max || y < info.min || y > info.max)
                fail(v,
                     "out of range [" + fmt_double(info.min) + ", " + fmt_double(info.max) + "]");
            out.push_back({x, y});
        }
        return out;
    }
};

}  // namespace

const std::vector<SettingInfo>& setting_table() {
    static const std::vector<SettingInfo> infos = [] {
        std::vector<SettingInfo> v;
        for (const Row& r : rows()) v.push_back(r.info);
        return v;
    }();
    return infos;
}

PrintSettings default_settings() {
    return PrintSettings{};
}

void SettingsLoader::set(const std::string& key, const std::string& raw, const std::string& file) {
    const auto& table = rows();
    auto it =
        std::find_if(table.begin(), table.end(), [&](const Row& r) { return key == r.info.name; });
    if (it == table.end()) {
        if (std::find(unknown_keys.begin(), unknown_keys.end(), key) == unknown_keys.end())
            unknown_keys.push_back(key);
        return;
    }
    Parser p{it->info, file};
    std::string value = it->info.type == SettingType::String ? unescape(raw) : raw;
    PrintSettings& s = settings;
    std::visit(
        [&](auto member) {
            using V = std::remove_reference_t<decltype(s.*member)>;
            if constexpr (std::is_same_v<V, double>) {
                if (it->info.type == SettingType::Percent) {
                    std::string v = value;
                    if (!v.empty() && v.back() == '%') v.pop_back();
                    s.*member = p.number(v) / 100.0;
                } else {
                    s.*member = p.number(value);
                }
            } else if constexpr (std::is_same_v<V, FloatOrPercent>) {
                s.*member = p.float_or_percent(value);
            } else if constexpr (std::is_same_v<V, int>) {
                double d = p.number(value);
                if (d != std::floor(d)) p.fail(value, "expected an integer");
                s.*member = int(d);
            } else if constexpr (std::is_same_v<V, bool>) {
                if (value == "1" || value == "true")
                    s.*member = true;
                else if (value == "0" || value == "false")
                    s.*member = false;
                else
                    p.fail(value, "expected 0 or 1");
            } else if constexpr (std::is_same_v<V, std::string>) {
                s.*member = value;
            } else if constexpr (std::is_same_v<V, std::vector<double>>) {
                s.*member = p.numbers(value);
            } else if constexpr (std::is_same_v<V, std::vector<Vec2>>) {
                s.*member = p.points(value);
            } else {  // enums: the index of the name in enum_values
                int k = enum_index(it->info.enum_values, value);
                if (k < 0 && it->info.enum_values == std::string(kSwitch))
                    k = value == "true" ? 1 : value == "false" ? 0 : -1;
                if (k < 0 && it->info.enum_values == std::string(kPatterns)) {
                    warnings.push_back("setting '" + key + "': pattern '" + value +
                                       "' is not supported, using rectilinear");
                    k = 0;
                }
                if (k < 0 && key == "gcode_flavor" &&
                    (value == "teacup" || value == "mach3" || value == "machinekit")) {
                    k = 0;  // plain RepRap G-code
                }
                if (k < 0) p.fail(value, std::string("expected one of ") + it->info.enum_values);
                s.*member = static_cast<V>(k);
            }
        },
        it->field);
}

void SettingsLoader::load_ini(const std::string& path) {
    std::string text = read_file(path);
    if (text.starts_with("\xEF\xBB\xBF"))
        text.erase(0, 3);  // a UTF-8 BOM is no part of the first key
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line[start] == '#' || line[start] == ';' ||
            line[start] == '[')
            continue;
        size_t eq = line.find('=');
        if (eq == std::string::npos) continue;
        std::string key = line.substr(start, eq - start);
        while (!key.empty() && std::isspace((unsigned char)key.back())) key.pop_back();
        std::string value = line.substr(eq + 1);
        if (!value.empty() && value.front() == ' ') value.erase(0, 1);
        set(key, value, path);
    }
}

void SettingsLoader::load_json(const std::string& path) {
    Json j = read_json_file(path);
    if (!j.is_object()) throw InputError(path, "expected a JSON object of settings");
    for (auto& item : j.items()) {
        const std::string key =
            item.key();  // not a structured binding: clang < 16 cannot capture those
        const Json& v = item.value();
        std::string text;
        auto scalar = [&](const Json& x) -> std::string {
            if (x.is_string()) return x.get<std::string>();
            if (x.is_boolean()) return x.get<bool>() ? "1" : "0";
            if (x.is_number()) return fmt_double(x.get<double>());
            throw InputError(path, "setting '" + key + "': expected a number, string or array");
        };
        if (v.is_array()) {
            for (size_t k = 0; k < v.size(); ++k) {
                if (k) text += ',';
                text += scalar(v[k]);
            }
        } else {
            text = scalar(v);
        }
        // JSON strings hold real newlines; set() unescapes, so escape backslashes first.
        set(key, v.is_string() ? escape(text) : text, path);
    }
}

void SettingsLoader::load(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".json")
        load_json(path);
    else
        load_ini(path);
}

std::string format_setting(const PrintSettings& s, const SettingInfo& info) {
    const auto& table = rows();
    auto it = std::find_if(table.begin(), table.end(),
                           [&](const Row& r) { return std::string(info.name) == r.info.name; });
    if (it == table.end()) return "";
    return std::visit(
        [&](auto member) -> std::string {
            using V = std::remove_cvref_t<decltype(s.*member)>;
            const V& v = s.*member;
            if constexpr (std::is_same_v<V, double>) {
                return info.type == SettingType::Percent ? fmt_double(v * 100) + "%"
                                                         : fmt_double(v);
            } else if constexpr (std::is_same_v<V, FloatOrPercent>) {
                return fmt_double(v.value) + (v.percent ? "%" : "");
            } else if constexpr (std::is_same_v<V, int>) {
                return std::to_string(v);
            } else if constexpr (std::is_same_v<V, bool>) {
                return v ? "1" : "0";
            } else if constexpr (std::is_same_v<V, std::string>) {
                return escape(v);
            } else if constexpr (std::is_same_v<V, std::vector<double>>) {
                std::string out;
                for (size_t k = 0; k < v.size(); ++k) {
                    if (k) out += ',';
                    out += fmt_double(v[k]);
                }
                return out;
            } else if constexpr (std::is_same_v<V, std::vector<Vec2>>) {
                std::string out;
                for (size_t k = 0; k < v.size(); ++k) {
                    if (k) out += ',';
                    out += fmt_double(v[k].x);
                    out += 'x';
                    out += fmt_double(v[k].y);
                }
                return out;
            } else {
                return split(info.enum_values, '|')[size_t(v)];
            }
        },
        it->field);
}

}  // namespace fab::slicer
