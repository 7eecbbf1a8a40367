// G-code output with PrusaSlicer's conventions (see DESIGN.md): header line, ;LAYER_CHANGE,
// ;Z:, ;HEIGHT:, ;TYPE:, ;WIDTH:, absolute E (M82) from the bead cross-section (flow.h), retraction
// on travels longer than retract_before_travel (with lift), tool changes T<n> with
// retract_length_toolchange, extruder offsets in software (coordinates in extruder 0's frame,
// thesis 1.4.2) or left to the firmware, start/end G-code with [placeholders], and the footer keys
// hosts read (filament used, estimated printing time, the settings).
#pragma once
#include <string>
#include <vector>

#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct GcodeOptions {
    std::string date_time;    // "YYYY-MM-DD at HH:MM:SS UTC"; empty = now
    std::string source_name;  // [input_filename_base]
    std::string generator = "fabsynth";  // "fabsynth 0.1.0" (the CLI adds its version)
};

struct GcodeOutput {
    std::string text;
    std::vector<double> filament_mm;  // per tool up to the highest used
    double print_time_s = 0;
    double travel_mm = 0;
};

GcodeOutput write_gcode(const std::vector<Layer>& layers, const PrintSettings& s,
                        const GcodeOptions& o = {});

// Placeholder values: [key], [key_N], {key}, {key[N]} from the settings, plus the context ones.
struct PlaceholderContext {
    int current_extruder = 0, next_extruder = 0, previous_extruder = -1;
    int layer_num = 0;
    double layer_z = 0;
    std::string input_filename_base;
};
std::string expand_placeholders(const std::string& text, const PrintSettings& s,
                                const PlaceholderContext& c);

// "1h 2m 3s" as PrusaSlicer writes it.
std::string format_duration(double seconds);

}  // namespace fab::slicer
