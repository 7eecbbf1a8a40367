// Writing the suggestions of MinWastage: per suggestion k, design_k.json (parameter values),
// cut_k.svg / cut_k.dxf (cutting plan with joints and kerf), model_k.obj (assembled model) and
// preview_k.png (3D view beside the layout); returns the report's figures.
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "furniture/cutting_plan.h"
#include "furniture/joints.h"
#include "furniture/min_wastage.h"

namespace fab::furniture {

std::vector<Board> to_pixels(const std::vector<BoardMm>& boards, double pixel);
// Errors naming a part that fits no board in any orientation (at the initial parameters).
void check_parts_fit(const Design& d, const std::vector<BoardMm>& boards, double pixel);

struct OutputOptions {
    double kerf = 0;  // the cut paths are offset by half of it
};

// Writes what each suggestion carries (its design values, its finished plan); decides nothing.
Json write_suggestions(const Design& d, const std::vector<BoardMm>& boards,
                       const MinWastageResult& r, const std::string& outdir,
                       const OutputOptions& o);

}  // namespace fab::furniture
