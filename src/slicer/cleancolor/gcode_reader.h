// A small reader of FFF G-code as written by fabsynth, PrusaSlicer and CuraEngine: linear moves
// with the active tool, whether they extrude, the feature type (;TYPE:), the extrusion width
// (;WIDTH:) and the layer (by the Z of extruding moves). Coordinates are the carriage's: the
// active tool deposits at XY + its extruder offset (the slicers subtract it when writing).
#pragma once
#include <string>
#include <vector>

#include "core/vec.h"

namespace fab::cleancolor {

struct GcodeSegment {
    Vec2 from, to;  // carriage positions, mm
    double z = 0;
    int layer = 0;  // 0-based, counted on extruding moves
    int tool = 0;
    bool extrude = false;
    double e = 0;          // filament length pushed over this segment (net of nothing)
    double feedrate = 0;   // mm/s
    double width = 0;      // from ;WIDTH:, 0 when unknown
    std::string type;      // ;TYPE: value (PrusaSlicer) or Cura's ;TYPE:
};

struct GcodeProgram {
    std::vector<GcodeSegment> segments;
    std::vector<double> filament_mm;  // net E per tool
    double footer_time_s = -1;        // "; estimated printing time (normal mode) = ..." if any
    int layers = 0;
    int tool_changes = 0;
};

// Throws InputError(file, "line N: ...") on malformed numbers.
GcodeProgram parse_gcode(const std::string& text, const std::string& name = "gcode");
GcodeProgram read_gcode(const std::string& path);

// Parses "1h 2m 3s" / "2d 1h 5m 10s" / "45s" into seconds; -1 if not a duration.
double parse_duration(const std::string& s);

}  // namespace fab::cleancolor
