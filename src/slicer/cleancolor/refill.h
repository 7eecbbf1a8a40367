// Refill (thesis 1.4.5): while a nozzle circulates inside the rampart channel, plastic is pushed
// through it to refill its hot chamber. The extrusion rate is fixed (e mm/s of filament); the
// travel speed over the channel piece of length L is chosen so that a volume v goes through:
//   s = L · e · π · f² / (4 · v),   capped at max_speed, off on the first layers.
// The thesis pushes v whatever L; on a piece of a few millimetres that is a bead wider than the
// channel (v = 2 mm³ over 1 mm at 0.2 mm layers: 10 mm wide). Here the volume of a piece is at
// most what a bead of max_width over L holds, v' = min(v, L · A(max_width, h)), and s is
// computed from v': the ;WIDTH: (and E) of a refill never exceeds max_width.
#pragma once
#include <vector>

#include "core/bitmap.h"
#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

struct RefillParams {
    double volume = 2.0;              // v, mm³ (thesis: 2)
    double extrusion_speed = 2.0;     // e, mm/s of filament (thesis: 2)
    double filament_diameter = 1.75;  // f, mm
    double max_speed = 120;           // mm/s (thesis: 120)
    int skip_layers = 2;              // no refill on the first layers (close to the bed)
    double min_length = 1.0;          // channel pieces shorter than this stay travel, mm
    double max_width = 1.0;           // mm: widest refill bead (2.5 nozzles; channel is 4 mm)
    double layer_height = 0.2;        // h of the layer, mm (for the bead cross-section)
};

// Volume (mm³) pushed over a refill piece of `length` mm: v, or less on short pieces.
double refill_volume(double length, const RefillParams& params = {});

// Travel speed over a piece of `length` mm pushing `volume` mm³ (default: refill_volume).
double refill_speed(double length, const RefillParams& params = {}, double volume = -1);
// Filament length (mm) pushed over a refill piece: v / (π f² / 4).
double refill_filament(const RefillParams& params = {});

// Splits a dense carriage travel path into travel and refill moves: a refill wherever nozzle i
// (carriage + offsets[i]) stays inside `channel` (the free space between the rampart walls) over
// at least min_length. `next_extruder` is preferred when several nozzles are in the channel.
std::vector<Move> split_refills(const Path& travel, int next_extruder, const Bitmap& channel,
                                const std::vector<Vec2>& offsets, const RefillParams& params);

}  // namespace fab::cleancolor
