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
    double kerf = 0;
    JointKind joints = JointKind::Auto;
    double pixel = 0.5;
};

// The final parts of a suggestion: joints added, re-laid out (slid, or re-docked) so the jointed
// outlines do not overlap.
struct FinalPlan {
    std::vector<PartGeometry> geometry;  // with joints
    std::vector<PlacedPart> placed;
    Layout layout;
    double usage = 0;  // exact: part area / bounding areas, with joints
    JointedParts joints;
};
FinalPlan final_plan(const Design& d, const std::vector<BoardMm>& boards, const Suggestion& s, const OutputOptions& o);

Json write_suggestions(const Design& d, const std::vector<BoardMm>& boards, const MinWastageResult& r,
                       const std::string& outdir, const OutputOptions& o);

}  // namespace fab::furniture
