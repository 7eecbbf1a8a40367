#include "slicer/support_material.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "slicer/flow.h"
#include "slicer/infill.h"

namespace fab::slicer {

namespace {
Paths layer_union(const Layer& l) {
    Paths u;
    for (const LayerRegion& r : l.regions) u.insert(u.end(), r.slices.begin(), r.slices.end());
    return l.regions.size() > 1 ? normalize(u) : u;
}
}  // namespace

SupportLayers support_layers(const std::vector<Layer>& layers, const std::vector<Vec3>& points,
                             const PrintSettings& s) {
    size_t n = layers.size();
    std::vector<Paths> object(n), contact(n), out(n);
    for (size_t l = 0; l < n; ++l) object[l] = layer_union(layers[l]);
    const double we = extrusion_width(s, Role::ExternalPerimeter, 0, false, first_layer_height(s));
    const double radius = std::max(s.support_material_spacing, 1.0);
    tbb::parallel_for(size_t(1), std::max<size_t>(n, 1), [&](size_t l) {
        Paths c = difference(object[l], offset(object[l - 1], we / 2));
        c = offset(offset(c, -we / 4), we / 4);  // no slivers along slopes
        Paths disks;
        for (const Vec3& p : points)
            if (std::abs(p.z - layers[l].z) < 1e-6) disks.push_back(circle({p.x, p.y}, radius, 16));
        contact[l] = unite(c, disks);
    });
    const double xy_gap = s.support_material_xy_spacing.of(we);
    const int gap =
        std::max(0, int(std::lround(s.support_material_contact_distance / s.layer_height)));
    Paths current;
    for (size_t k = n; k-- > 0;) {
        size_t above = k + 1 + size_t(gap);
        if (above < n && !contact[above].empty()) current = unite(current, contact[above]);
        if (current.empty()) continue;
        current = difference(current, offset(object[k], xy_gap));
        // later layers of the gap must not touch the object above either
        for (size_t g = 1; g <= size_t(gap) && k + g < n; ++g)
            current = difference(current, object[k + g]);
        current = clean(current, 0.01);
        out[k] = current;
    }
    // interface: the support within interface_layers layers under a contact area of the object
    SupportLayers r;
    r.interface.resize(n);
    const size_t layers_dense = size_t(std::max(0, s.support_material_interface_layers));
    const size_t layers_bottom = s.support_material_bottom_interface_layers < 0
                                     ? layers_dense
                                     : size_t(s.support_material_bottom_interface_layers);
    tbb::parallel_for(size_t(0), n, [&](size_t k) {
        if (out[k].empty() || (layers_dense == 0 && layers_bottom == 0)) return;
        Paths under;  // contact areas above, and the object's top surfaces below
        for (size_t j = 1; j <= layers_bottom && j <= k; ++j)
            under.insert(under.end(), object[k - j].begin(), object[k - j].end());
        for (size_t j = 0; j < layers_dense; ++j) {
            size_t c = k + 1 + size_t(gap) + j;
            if (c < n && !contact[c].empty()) {  // under the object, not the disks' rims
                Paths touching = intersection(contact[c], object[c]);
                under.insert(under.end(), touching.begin(), touching.end());
            }
        }
        if (under.empty()) return;
        r.interface[k] = clean(intersection(out[k], normalize(under)), 0.01);
        if (!r.interface[k].empty()) out[k] = clean(difference(out[k], r.interface[k]), 0.01);
    });
    r.base = std::move(out);
    return r;
}

std::vector<Paths> support_regions(const std::vector<Layer>& layers,
                                   const std::vector<Vec3>& points, const PrintSettings& s) {
    SupportLayers r = support_layers(layers, points, s);
    for (size_t k = 0; k < r.base.size(); ++k)
        if (!r.interface[k].empty()) r.base[k] = unite(r.base[k], r.interface[k]);
    return r.base;
}

void add_support_material(std::vector<Layer>& layers, const std::vector<Vec3>& points,
                          const PrintSettings& s) {
    SupportLayers regions = support_layers(layers, points, s);
    int extruder = std::max(0, s.support_material_extruder - 1);
    int interface_extruder = std::max(0, s.support_material_interface_extruder - 1);
    tbb::parallel_for(size_t(0), layers.size(), [&](size_t l) {
        Layer& layer = layers[l];
        if (!regions.base[l].empty()) {
            Flow f = role_flow(s, Role::SupportMaterial, extruder, layer);
            Paths area = offset(regions.base[l], -f.width / 2);
            for (Path& ring : area) {
                if (ring.size() < 3 || std::abs(signed_area(ring)) < f.width * f.width) continue;
                ExtrusionPath e;
                e.polyline = ring;
                e.role = Role::SupportMaterial;
                e.extruder = extruder;
                e.width = f.width;
                e.height = f.height;
                e.closed = true;
                e.island = -1;
                layer.paths.push_back(std::move(e));
            }
            InfillParams p;
            p.pattern = FillPattern::Rectilinear;
            p.flow = f;
            p.density = std::min(1.0, f.spacing() / (s.support_material_spacing + f.spacing()));
            p.angle_deg = s.support_material_angle + 90;
            p.role = Role::SupportMaterial;
            p.extruder = extruder;
            p.layer_index = 0;
            auto lines = fill_area(area, p);
            for (ExtrusionPath& e : lines) e.island = -1;
            layer.paths.insert(layer.paths.end(), lines.begin(), lines.end());
        }
        if (!regions.interface[l].empty()) {
            // dense lines across the base pattern, reaching the edge of the region
            Flow f = role_flow(s, Role::SupportMaterialInterface, interface_extruder, layer);
            InfillParams p;
            p.pattern = FillPattern::Rectilinear;
            p.flow = f;
            p.density = s.support_material_interface_spacing > 0
                            ? std::min(1.0, f.spacing() / (s.support_material_interface_spacing +
                                                           f.spacing()))
                            : 1.0;
            p.angle_deg = s.support_material_angle;
            p.role = Role::SupportMaterialInterface;
            p.extruder = interface_extruder;
            p.layer_index = 0;
            auto lines = fill_area(offset(regions.interface[l], -f.spacing() / 2), p);
            for (ExtrusionPath& e : lines) e.island = -1;
            layer.paths.insert(layer.paths.end(), lines.begin(), lines.end());
        }
    });
}

}  // namespace fab::slicer
