#include "slicer/flow.h"

namespace fab::slicer {

double first_layer_height(const PrintSettings& s) {
    return s.first_layer_height.of(s.layer_height);
}

double extrusion_width(const PrintSettings& s, Role role, int extruder, bool first_layer,
                       double flh) {
    double nozzle = per_extruder(s.nozzle_diameter, extruder);
    if (first_layer && s.first_layer_extrusion_width.value > 0)
        return s.first_layer_extrusion_width.of(flh);
    const FloatOrPercent* opt = nullptr;
    switch (role) {
        case Role::ExternalPerimeter:
            opt = &s.external_perimeter_extrusion_width;
            break;
        case Role::Perimeter:
            opt = &s.perimeter_extrusion_width;
            break;
        case Role::InternalInfill:
            opt = &s.infill_extrusion_width;
            break;
        case Role::SolidInfill:
        case Role::BridgeInfill:
        case Role::GapFill:
            opt = &s.solid_infill_extrusion_width;
            break;
        case Role::TopSolidInfill:
            opt = &s.top_infill_extrusion_width;
            break;
        case Role::SupportMaterial:
        case Role::SupportMaterialInterface:
            opt = &s.support_material_extrusion_width;
            break;
        default:
            opt = &s.perimeter_extrusion_width;
            break;
    }
    if (opt->value > 0) return opt->of(nozzle);
    if (s.extrusion_width.value > 0) return s.extrusion_width.of(nozzle);
    if (role == Role::TopSolidInfill || role == Role::SupportMaterial ||
        role == Role::SupportMaterialInterface)
        return nozzle;
    if (role == Role::SkirtBrim) return extrusion_width(s, Role::Perimeter, extruder, false, flh);
    return 1.125 * nozzle;
}

Flow role_flow(const PrintSettings& s, Role role, int extruder, const Layer& layer) {
    Flow f;
    f.height = layer.height;
    if (role == Role::BridgeInfill && layer.index > 0) {
        f.bridge = true;
        f.width = per_extruder(s.nozzle_diameter, extruder);  // thick bridges
        return f;
    }
    f.width = extrusion_width(s, role, extruder, layer.index == 0, first_layer_height(s));
    return f;
}

}  // namespace fab::slicer
