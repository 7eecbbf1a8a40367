#include "slicer/cleancolor/clean_color_settings.h"

#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace fab::cleancolor {

const std::vector<CleanColorSetting>& clean_color_settings() {
    static const std::vector<CleanColorSetting> table = {
        {"clean_color", "0", "all Clean Color stages (thesis ch. 1); same as --clean-color"},
        {"azimuth_optimization", "0", "turn the part about Z to minimise ghost interference (1.2)"},
        {"azimuth_step", "10", "degrees between tested azimuths"},
        {"rampart", "0", "double wall around the part, printed first on every layer (1.3)"},
        {"rampart_gap", "2", "mm from the part to the first wall"},
        {"rampart_spacing", "4", "mm between the two walls"},
        {"rampart_speed", "120", "mm/s"},
        {"inclusion_ordering", "0", "inclusion-tree order of paths, inner first (1.4.3)"},
        {"group_extruders", "auto",
         "1: one colour after the other on each layer (as far as the inclusion tree allows); "
         "0: colours mixed; auto: 1 with cc_ordering=tree or best, 0 with nearest"},
        {"cc_ordering", "nearest",
         "tree: the thesis's fixed post-order (1.4.3) | nearest: each next path the one the "
         "navigation reaches first, children still before their parent | best: both, the "
         "cheaper per layer"},
        {"rampart_discount_penalty", "0",
         "1: the rampart edges' 10x discount applies to the ooze penalty too (thesis); 0: to "
         "their length only (the penalty there is the other nozzles', over the part)"},
        {"printed_penalty", "1",
         "the ooze penalty counts plastic: other colours' beads of this layer printed so far "
         "and of the layer below where this layer has none of the nozzle's colour; 0: the "
         "colours' regions (thesis)"},
        {"future_penalty", "0",
         "with printed_penalty: fraction of the penalty charged over another colour's bead of "
         "this layer before it is printed (look-ahead), the rest once printed"},
        {"seam_relative", "1",
         "a seam costs what it adds over the loop's least visible point (any point of a round "
         "loop is free); 0: its visibility"},
        {"loop_link_radius", "30", "mm: infill ends link straight to loops this close"},
        {"open_link_radius", "5",
         "mm: infill ends link straight to other infills' ends this close"},
        {"travel_planner", "0", "navigation-graph travels avoiding other colours (1.4.4)"},
        {"planner_resolution", "0.2", "mm per cell of the navigation grid"},
        {"go_around", "4", "go-around pathways at this many nozzle widths"},
        {"entry_slack", "5",
         "mm: a cyclic path's other entries are tried up to this much travel beyond the cheapest"},
        {"travel_weight", "1", "Wd: cost of 1 mm of travel"},
        {"mismatch_penalty", "20",
         "Mi: cost of 1 mm of a nozzle over another colour (x visibility)"},
        {"seam_weight", "100", "cost of a fully visible seam (Z term)"},
        {"refill", "0", "re-prime the idle nozzle while it circulates in the rampart (1.4.5)"},
        {"refill_volume", "2", "mm^3 pushed per refill"},
        {"refill_extrusion_speed", "2", "mm/s of filament during refill"},
        {"refill_max_speed", "120", "mm/s cap of the refill travel speed"},
        {"refill_skip_layers", "2", "no refill on the first layers"},
        {"refill_max_width", "1",
         "mm: short channel pieces push less than refill_volume, no bead wider than this"},
        {"seam_position", "hidden",
         "with Clean Color: hidden (concave corners, 1.6) | occlusion (AO) | nearest"},
        {"ao_rays", "32", "rays per surface sample of the ambient occlusion"},
        {"ao_cell", "1", "mm, cell of the sparse visibility grid"},
    };
    return table;
}

namespace {

double number(const std::string& key, const std::string& v, double lo, double hi) {
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(x >= lo && x <= hi)) {
        char range[64];
        std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
        throw InputError(
            "", "setting '" + key + "': expected a number in " + range + ", got '" + v + "'");
    }
    return x;
}

bool flag(const std::string& key, const std::string& v) {
    if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
    if (v == "0" || v == "false" || v == "no" || v == "off") return false;
    throw InputError("", "setting '" + key + "': expected 0 or 1, got '" + v + "'");
}

}  // namespace

bool apply_clean_color_setting(CleanColorParams& p, const std::string& k, const std::string& v) {
    if (k == "clean_color") {
        bool on = flag(k, v);
        p.azimuth = p.rampart = p.ordering = p.planner = p.refill = on;
    } else if (k == "azimuth_optimization")
        p.azimuth = flag(k, v);
    else if (k == "azimuth_step")
        p.azimuth_params.step_deg = number(k, v, 0.5, 180);
    else if (k == "rampart")
        p.rampart = flag(k, v);
    else if (k == "rampart_gap")
        p.rampart_params.gap = number(k, v, 0.2, 50);
    else if (k == "rampart_spacing")
        p.rampart_params.spacing = number(k, v, 0.5, 50);
    else if (k == "rampart_speed")
        p.rampart_params.speed = number(k, v, 1, 1000);
    else if (k == "inclusion_ordering")
        p.ordering = flag(k, v);
    else if (k == "cc_ordering") {
        if (v != "tree" && v != "nearest" && v != "best")
            throw InputError(
                "", "setting 'cc_ordering': expected tree, nearest or best, got '" + v + "'");
        p.order_mode = v == "tree"      ? OrderMode::Tree
                       : v == "nearest" ? OrderMode::Nearest
                                        : OrderMode::Best;
    } else if (k == "travel_planner")
        p.planner = flag(k, v);
    else if (k == "group_extruders")
        p.group_extruders = v == "auto" ? -1 : flag(k, v) ? 1 : 0;
    else if (k == "seam_weight")
        p.nav.seam_weight = number(k, v, 0, 1e6);
    else if (k == "planner_resolution")
        p.nav.resolution = p.inclusion.resolution = number(k, v, 0.01, 1);
    else if (k == "rampart_discount_penalty")
        p.nav.discount_penalty = flag(k, v);
    else if (k == "printed_penalty")
        p.nav.printed_only = flag(k, v);
    else if (k == "future_penalty")
        p.nav.future_weight = number(k, v, 0, 1);
    else if (k == "seam_relative")
        p.nav.seam_relative = flag(k, v);
    else if (k == "loop_link_radius")
        p.nav.loop_link_radius = number(k, v, 0, 1000);
    else if (k == "open_link_radius")
        p.nav.open_link_radius = number(k, v, 0, 50);
    else if (k == "go_around")
        p.nav.go_around = number(k, v, 0.5, 50);
    else if (k == "refill_max_width")
        p.refill_params.max_width = number(k, v, 0.1, 20);
    else if (k == "entry_slack")
        p.entry_slack_mm = number(k, v, 0, 1000);
    else if (k == "travel_weight")
        p.nav.wd = number(k, v, 0, 1000);
    else if (k == "mismatch_penalty")
        p.nav.mismatch = number(k, v, 0, 1e6);
    else if (k == "refill")
        p.refill = flag(k, v);
    else if (k == "refill_volume")
        p.refill_params.volume = number(k, v, 0.01, 100);
    else if (k == "refill_extrusion_speed")
        p.refill_params.extrusion_speed = number(k, v, 0.01, 100);
    else if (k == "refill_max_speed")
        p.refill_params.max_speed = number(k, v, 1, 1000);
    else if (k == "refill_skip_layers")
        p.refill_params.skip_layers = int(number(k, v, 0, 1e6));
    else if (k == "seam_position") {
        if (v == "hidden" || v == "occlusion") {
            p.nav.seam = v == "hidden" ? SeamMode::Hidden : SeamMode::Occlusion;
            return true;
        }
        p.nav.seam = SeamMode::Nearest;  // the slicer's own values (aligned, nearest, ...)
        return false;
    } else if (k == "ao_rays")
        p.visibility.rays = int(number(k, v, 1, 4096));
    else if (k == "ao_cell")
        p.visibility.cell = number(k, v, 0.05, 100);
    else
        return false;
    return true;
}

}  // namespace fab::cleancolor
