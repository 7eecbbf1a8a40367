// Print time of a sequence of moves with a trapezoidal velocity profile, as PrusaSlicer 2.5's
// GCodeProcessor estimates it: accelerations per move kind (extruding, travel, retraction), axis
// limits of X, Y, Z and E, entry speeds from rest and junction speeds limited by the jerk of each
// axis E included (the classic Marlin planner: backward and forward passes over the moves).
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
    double accel_extruding = 1500, accel_travel = 1500, accel_retracting = 1500;
    double accel_x = 9000, accel_y = 9000, accel_z = 500, accel_e = 10000;
    double feed_x = 500, feed_y = 500, feed_z = 12, feed_e = 120;
    double jerk_x = 10, jerk_y = 10, jerk_z = 0.2, jerk_e = 2.5;
};
MachineLimits machine_limits(const PrintSettings& s);

// Seconds to execute the moves, starting and ending at rest.
double estimate_time(const std::vector<Move>& moves, const MachineLimits& m);

}  // namespace fab::slicer
