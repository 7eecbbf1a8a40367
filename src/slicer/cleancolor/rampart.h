// The rampart (thesis 1.3): a disposable double wall around the part that wipes the oozing
// nozzles and gives them a channel to circulate and refill in. Its outline is the silhouette of
// the whole print seen from above with its holes removed (only the component of the background
// touching the border is kept outside), offset by `gap` for the first wall and `spacing` more for
// the second; the walls are extruded at every height and printed first on each layer, each piece
// by the extruder whose idle nozzles stay off the part meanwhile (rampart_strokes).
#pragma once
#include <vector>

#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

struct RampartParams {
    double gap = 2.0;      // part to first wall, mm (thesis: 2)
    double spacing = 4.0;  // first wall to second wall, mm (thesis: 4)
    double speed = 120;    // mm/s (thesis: 120)
    double width = 0.45;   // extrusion width, mm
    // mm: the walls' and the channel's rings deviate this much at most from the exact offsets
    // (PrusaSlicer's gcode_resolution is 0.0125): the silhouette is the union of every layer's
    // outline, thousands of vertices on a mesh like the bunny, each a G-code move at 120 mm/s.
    double resolution = 0.02;
};

struct Rampart {
    Paths silhouette;  // hole-free outline of the print seen from above
    Paths inner_wall;  // rings at `gap`
    Paths outer_wall;  // rings at gap + spacing
    Paths channel;     // rings half-way between the walls: the circulation pathway
};

// From the colour regions of every layer (all extruders).
Rampart rampart(const std::vector<ColorLayer>& layers, const RampartParams& params = {});
Rampart rampart_from_silhouette(const Paths& silhouette, const RampartParams& params = {});

// Silhouette without holes: union of all regions of all layers, outer rings only.
Paths silhouette(const std::vector<ColorLayer>& layers);

// The rampart strokes of one layer. While one nozzle prints a wall the idle ones trace its
// ghost, the wall shifted by the offsets between them (thesis 1.4.2): each wall is cut into
// arcs, each printed by the extruder whose idle nozzles' ghosts land off the silhouette there
// (on a convex part: the half of the ring on the side the idle nozzles sit), so that while the
// rampart is printed no idle nozzle passes over the part. A ring of one extruder all round
// stays closed and starts at the point farthest along (idle offsets - printing offset).
std::vector<Stroke> rampart_strokes(const Rampart& r, const std::vector<Vec2>& offsets,
                                    const RampartParams& params = {});

// Index of the vertex of `ring` maximising dot(p, direction).
int extreme_vertex(const Path& ring, Vec2 direction);

}  // namespace fab::cleancolor
