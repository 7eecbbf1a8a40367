// Support material under overhangs and detected support points: contact areas (the part of a
// layer more than half an extrusion width beyond the layer below, plus a disk around each
// support point) are projected down layer by layer, kept clear of the object by
// support_material_xy_spacing and of its underside by support_material_contact_distance, and
// filled with rectilinear lines every support_material_spacing plus a sheath loop (PrusaSlicer's
// grid style). The top support_material_interface_layers layers under each contact area are
// interface layers: dense lines (support_material_interface_spacing, 0 = solid) across the
// base pattern, so that the underside of the object rests on a closed surface; likewise the
// support_material_bottom_interface_layers layers where support stands on the object.
#pragma once
#include <vector>

#include "core/vec.h"
#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct SupportLayers {
    std::vector<Paths> base;       // sparse support per layer
    std::vector<Paths> interface;  // dense interface per layer (disjoint from base)
};
SupportLayers support_layers(const std::vector<Layer>& layers, const std::vector<Vec3>& points,
                             const PrintSettings& s);
// Support regions per layer, base and interface together (for tests and previews).
std::vector<Paths> support_regions(const std::vector<Layer>& layers,
                                   const std::vector<Vec3>& points, const PrintSettings& s);
// Appends Role::SupportMaterial paths to each layer.
void add_support_material(std::vector<Layer>& layers, const std::vector<Vec3>& points,
                          const PrintSettings& s);

}  // namespace fab::slicer
