// Refill (thesis 1.4.5): while a nozzle circulates inside the rampart channel, plastic is pushed
// through it to refill its hot chamber. The extrusion rate is fixed (e mm/s of filament); the
// travel speed over the channel piece of length L is chosen so that a volume v goes through:
//   s = L · e · π · f² / (4 · v),   capped at max_speed, off on the first layers.
#pragma once
#include <vector>

#include "core/bitmap.h"
#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

struct RefillParams {
    double volume = 2.0;             // v, mm³ (thesis: 2)
    double extrusion_speed = 2.0;    // e, mm/s of filament (thesis: 2)
    double filament_diameter = 1.75; // f, mm
    double max_speed = 120;          // mm/s (thesis: 120)
    int skip_layers = 2;             // no refill on the first layers (close to the bed)
    double min_length = 1.0;         // channel pieces shorter than this stay travel, mm
};

double refill_speed(double length, const RefillParams& params = {});
// Filament length (mm) pushed over a refill piece: v / (π f² / 4).
double refill_filament(const RefillParams& params = {});

// Splits a dense carriage travel path into travel and refill moves: a refill wherever nozzle i
// (carriage + offsets[i]) stays inside `channel` (the free space between the rampart walls) over
// at least min_length. `next_extruder` is preferred when several nozzles are in the channel.
std::vector<Move> split_refills(const Path& travel, int next_extruder, const Bitmap& channel,
                                const std::vector<Vec2>& offsets, const RefillParams& params);

}  // namespace fab::cleancolor
