#include "slicer/toolpath.h"

namespace fab::slicer {

std::string_view role_name(Role r) {
    switch (r) {
        case Role::ExternalPerimeter:
            return "External perimeter";
        case Role::Perimeter:
            return "Perimeter";
        case Role::InternalInfill:
            return "Internal infill";
        case Role::SolidInfill:
            return "Solid infill";
        case Role::TopSolidInfill:
            return "Top solid infill";
        case Role::BridgeInfill:
            return "Bridge infill";
        case Role::GapFill:
            return "Gap fill";
        case Role::SkirtBrim:
            return "Skirt/Brim";
        case Role::SupportMaterial:
            return "Support material";
        case Role::Rampart:
            return "Rampart";
        case Role::Refill:
            return "Refill";
        case Role::SupportMaterialInterface:
            return "Support material interface";
        case Role::OverhangPerimeter:
            return "Overhang perimeter";
    }
    return "Perimeter";
}

}  // namespace fab::slicer
