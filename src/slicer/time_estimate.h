// Print time of a sequence of moves with a trapezoidal velocity profile: accelerations per move
// kind (extruding, travel), axis limits, and junction speeds limited by the jerk (the classic
// Marlin planner: forward and backward passes over the move list).
#pragma once
#include <vector>

#include "core/vec.h"
#include "slicer/settings.h"

namespace fab::slicer {

struct Move {
    Vec3 delta;        // mm
    double e = 0;      // filament (mm); E-only moves are retractions
    double speed = 0;  // requested mm/s
    bool extruding = false;
};

struct MachineLimits {
    double accel_extruding = 1500, accel_travel = 1500;
    double accel_x = 9000, accel_y = 9000, accel_z = 500;
    double feed_x = 500, feed_y = 500, feed_z = 12, feed_e = 120;
    double jerk_xy = 10;
};
MachineLimits machine_limits(const PrintSettings& s);

// Seconds to execute the moves, starting and ending at rest.
double estimate_time(const std::vector<Move>& moves, const MachineLimits& m);

}  // namespace fab::slicer
