// Part geometry synthesis (thesis 2.1.3): each part is extruded over its depth interval,
// z ∈ [(t+s)·l, (t+s)(h+1) − s], then carved by the time sweeps (dilated by the clearance) of the
// parts it includes or touches; hinges get an axle through the including part (or a pin with a
// retaining lip between layered parts), clearance holes and local bulges; free assemblies get
// fins that run in grooves of the parts they slide against. The result is a stack of slabs with
// a 2D section each (exactly what the mesh is built from), in the part's own frame.
#pragma once
#include <string>
#include <vector>

#include "mechanism/analysis.h"
#include "mechanism/depth_csp.h"

namespace fab::mechanism {

struct GeometryParams {
    double t = 2.0;                // mm, minimal thickness (one layer)
    double s = 0.4;                // mm, spacing between consecutive layers
    double clearance = 0.4;        // mm, dilation of carved sweeps (contact tolerance)
    double axle_diameter = 5.0;    // mm
    double hinge_wall = 1.2;       // mm, material kept around a hole or an axle (bulge)
    double lip_height = 0.6;       // mm, retaining lip at the end of a pin between layered parts
    double lip_extra = 0.8;        // mm, how much wider than the pin the lip is
    double fin_width = 1.0;        // mm, how far a fin protrudes into the neighbour
    double fin_thickness = 0.8;    // mm, fin height, centred in the shared layer
    double fin_z_clearance = 0.2;  // mm, groove clearance above and below a fin
    double sweep_step = 0.5;       // mm, interpolation of sweeps used for carving
    double sweep_repeat = 0.05;    // mm, a carving pose this close to an earlier one is left out
    int circle_segments = 48;
};

struct Slab {
    double z0 = 0, z1 = 0;
    Paths section;  // in the part's frame
};

struct PartSolid {
    std::string name;
    int node = -1;
    int part = -1;            // scene part, -1 for the chassis
    Pose pose;                // printed placement (time 0); identity for the chassis
    std::vector<Slab> slabs;  // increasing z, contiguous (empty sections allowed in between)
    int fins = 0, pins = 0, holes = 0;
};

struct ChassisShape {
    Paths outline;            // world, mm; empty when there is no chassis
    bool crankshaft = false;  // extruded over its interval and carved (keeping the layer spacing
                              // from the parts above and below), instead of two plates
};

double z_bottom(int l, const GeometryParams& g);  // (t+s)·l
double z_top(int h, const GeometryParams& g);     // (t+s)(h+1) − s

std::vector<PartSolid> build_parts(const Scene& scene, const Simulation& sim, const Analysis& an,
                                   const LayoutGraph& graph, const DepthLayout& depth,
                                   const ChassisShape& chassis, const GeometryParams& params = {});

}  // namespace fab::mechanism
