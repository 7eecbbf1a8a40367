// Parts for `fabsynth nest` from the drawings makers cut: DXF (LINE, ARC, CIRCLE, ELLIPSE,
// LWPOLYLINE with bulges, POLYLINE, SPLINE; $INSUNITS) and SVG (path, rect, circle, ellipse,
// polygon, polyline, line; transforms; width/height/viewBox units). Curves are flattened,
// open pieces chained end to end into closed contours, and contours nested: a contour inside an
// outer one is its hole, a contour inside a hole the outer of another part. Everything in mm.
#pragma once
#include <string>
#include <vector>

#include "core/polygon.h"

namespace fab::furniture {

struct ImportParams {
    double tolerance = 0.05;  // mm: largest chord error of flattened curves
    double join = 0.01;       // mm: end points closer than this are one point
};

struct ImportedPart {
    std::string name;   // file stem and index, or the layer
    std::string layer;  // DXF layer, SVG id of the element ("" when none)
    Paths shape;        // outer counter-clockwise first, then its holes clockwise
};

// Each throws InputError(file, ...) for an unreadable file, an open contour (naming where it
// ends), crossing contours or a drawing without any closed contour.
std::vector<ImportedPart> read_dxf_parts(const std::string& file, const ImportParams& p = {});
std::vector<ImportedPart> read_svg_parts(const std::string& file, const ImportParams& p = {});
// By extension (.dxf or .svg, any case).
std::vector<ImportedPart> read_parts(const std::string& file, const ImportParams& p = {});

// The same from text already in memory (tests); `file` names it in errors.
std::vector<ImportedPart> parse_dxf_parts(const std::string& text, const std::string& file,
                                          const ImportParams& p = {});
std::vector<ImportedPart> parse_svg_parts(const std::string& text, const std::string& file,
                                          const ImportParams& p = {});

// Pieces of a drawing before they are joined: closed rings and open polylines (mm, any
// orientation), each with its layer.
struct DrawingPiece {
    Path points;
    bool closed = false;
    std::string layer;
};
// Chains the open pieces, nests the contours, names the parts after the file: STEM-1, -2, ...
std::vector<ImportedPart> parts_from_pieces(std::vector<DrawingPiece> pieces,
                                            const std::string& file, const ImportParams& p);

}  // namespace fab::furniture
