// The slicing chain, from a model (volumes with extruders) to ordered layers and G-code:
//   place_on_bed -> make_layers (mesh_slicer, layer_regions) -> make_toolpaths (perimeters,
//   infill, skirt/brim, support material) -> support points -> order_layers -> write_gcode.
// `slice()` runs it all; the stage functions are public so Clean Color (and the server) can
// run part of the chain and insert its own stages between make_toolpaths and write_gcode.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "slicer/settings.h"
#include "slicer/toolpath.h"

namespace fab::slicer {

struct SliceOptions {
    bool center = true;             // centre the assembly on the bed and drop it to z = 0
    bool support_points = true;     // run thesis Algorithm 1 (reported as support_points)
    bool write_gcode = true;        // fill SliceResult::gcode
    std::string date_time;          // header "YYYY-MM-DD at HH:MM:SS"; empty = now (UTC)
    std::string source_name;        // for the header / object label
    // Called after toolpaths are made, before ordering and G-code (Clean Color plugs in here).
    std::function<void(std::vector<Layer>&, const PrintSettings&)> after_toolpaths;
};

struct SliceFigures {
    int layers = 0;
    std::vector<double> filament_mm;  // per extruder used (index = tool)
    double print_time_s = 0;
    double travel_mm = 0;
    long support_points = 0;
    std::map<std::string, double> seconds;  // per stage and "total"
};

struct SliceResult {
    std::vector<Layer> layers;
    std::vector<Vec3> support_points;
    std::vector<int> support_points_per_layer;
    SliceFigures figures;
    std::string gcode;
    Bounds3 placed_bounds;
    std::vector<std::string> warnings;
};

// Stages. Warnings are appended to `warnings` (the CLI prints each once).
// Checks the model (empty, NaN, larger than the bed: InputError naming `file`), centres it on
// the bed (when center) and drops it to z = 0.
Model place_on_bed(Model model, const PrintSettings& s, bool center, const std::string& file);
// Print heights (top z, height) of every layer, PrusaSlicer's rule (first layer, then layer
// height while the mid-height is below the top).
std::vector<std::pair<double, double>> layer_heights(double object_height, const PrintSettings& s);
// Slices every volume and resolves overlaps between extruders: layers with regions, no paths.
std::vector<Layer> make_layers(const Model& placed, const PrintSettings& s,
                               std::vector<std::string>& warnings);
// Perimeters, infill (solid/bridge/sparse), skirt/brim and, when enabled, support material.
void make_toolpaths(std::vector<Layer>& layers, const PrintSettings& s);
// Orders the paths of each layer (inner-to-outer inclusion order, nearest neighbour).
void order_layers(std::vector<Layer>& layers, const PrintSettings& s);

SliceResult slice(const Model& model, const PrintSettings& s, const SliceOptions& o = {});

}  // namespace fab::slicer
