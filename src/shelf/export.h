// Everything `fabsynth shelf` writes into its output folder: shelf.json, shelf.obj, shelf.3mf,
// views.png, cutlist.csv, cutlist.svg, the printable plans (plans-N.svg, one per page, and
// plans.pdf: plans.h) and report.json (figures named as in DESIGN.md).
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "core/mesh.h"
#include "shelf/cutlist.h"
#include "shelf/plank.h"

namespace fab::shelf {

Model shelf_model(const Shelf& s);      // one volume per plank
std::string shelf_obj(const Shelf& s);  // one OBJ object per plank

// Figures of a shelf: planks, wood_length_mm, stable, margin_mm, supported_boxes, collisions,
// connected, stock_planks, waste_percent.
Json shelf_figures(const Shelf& s, const CutList& cuts);

// Writes every output into `dir` (created). Warnings (e.g. 3MF not available) are appended.
// Returns the figures.
Json write_shelf_outputs(const std::string& dir, const Shelf& s,
                         std::vector<std::string>& warnings);

}  // namespace fab::shelf
