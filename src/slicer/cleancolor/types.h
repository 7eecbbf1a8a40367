// Plain value types of the Clean Color stages (thesis chapter 1): a layer as strokes tagged with
// an extruder and a role, the colour regions of the slice, and the planned sequence of moves.
// Extruders are 0-based here; extruder i's nozzle sits at carriage + offsets[i] (offsets[0] = 0).
#pragma once
#include <string>
#include <vector>

#include "core/polygon.h"

namespace fab::cleancolor {

enum class Role { ExternalPerimeter, Perimeter, Infill, SolidInfill, Rampart, Refill, Other };

// A print path in world coordinates (where the plastic lands).
struct Stroke {
    Path points;
    bool closed = true;
    int extruder = 0;
    Role role = Role::Perimeter;
    double width = 0.45;  // mm
};

struct ColorLayer {
    double z = 0;       // top of the layer, mm
    double height = 0;  // layer thickness, mm
    std::vector<Paths> regions;   // per extruder: the slice area of that colour
    std::vector<Stroke> strokes;  // print paths, any order
};

// One element of the planned layer: a print (stroke, in world coordinates, in print order, with
// the chosen start point first) or a travel of the carriage reference (extruder 0's frame).
struct Move {
    bool travel = false;
    Path points;         // print: deposit positions; travel: carriage positions
    int extruder = 0;    // print: the active extruder; travel: the extruder active afterwards
    Role role = Role::Perimeter;
    bool closed = false;  // print of a cyclic path (returns to points.front())
    double width = 0.45;
    double speed = 0;  // mm/s; 0 = the role's default
    double filament_mm = 0;  // > 0: filament pushed over the whole move (refill), else from width
    int source = -1;         // print: index of the stroke it prints
};

struct LayerPlan {
    double z = 0, height = 0;
    std::vector<Move> moves;
};

const char* role_name(Role r);  // PrusaSlicer ;TYPE: name ("External perimeter", "Rampart", ...)

}  // namespace fab::cleancolor
