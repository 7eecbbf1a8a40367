// The one G-code reader (ours, PrusaSlicer's, CuraEngine's): every XY move with the active
// tool, whether it extrudes, its feature type (;TYPE:), extrusion width (;WIDTH:) and layer (by
// the Z of extruding moves). Coordinates are the carriage's: the active tool deposits at XY +
// its extruder offset (the slicers subtract it when writing). The Clean Color ooze analysis
// reads the moves; `summarize_gcode` (gcode_reader.h) groups them into layers for comparisons.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "core/polygon.h"

namespace fab::slicer {

struct GcodeSegment {
    Vec2 from, to;  // carriage positions, mm
    double z = 0;
    int layer = 0;  // 0-based, counted on extruding moves
    int tool = 0;
    bool extrude = false;
    double e = 0;         // filament length pushed over this segment
    double feedrate = 0;  // mm/s
    double width = 0;     // from ;WIDTH:, 0 when unknown
    std::string type;     // ;TYPE: value (PrusaSlicer's and Cura's comment)
};

struct GcodeProgram {
    std::vector<GcodeSegment> segments;
    std::vector<double> filament_mm;  // net E per tool
    double footer_time_s = -1;        // "; estimated printing time (normal mode) = ..." if any
    int layers = 0;
    int tool_changes = 0;
    long moves = 0;   // G0/G1/G2/G3 commands
    Bounds2 visited;  // every XY the head reaches once X and Y are known (after G28: both given)
};

// Throws InputError(name, "line N: ...") on malformed numbers or tools.
GcodeProgram parse_gcode(const std::string& text, const std::string& name = "gcode");
GcodeProgram read_gcode_file(const std::string& path);

// The X, Y, Z, E and F words of one command, read from `from` on in a line without its comment:
// each letter names its axis, `number` says whether a finite number follows it.
struct AxisWords {
    enum { X, Y, Z, E, F };
    bool has[5] = {};
    bool number[5] = {};
    double value[5] = {};
    char bad = 0;  // the first letter in the line not followed by a number, 0 if none
};
AxisWords read_axis_words(std::string_view line, size_t from);

// Parses "1h 2m 3s" / "2d 1h 5m 10s" / "45s" into seconds; -1 if not a duration.
double parse_duration(const std::string& s);

}  // namespace fab::slicer
