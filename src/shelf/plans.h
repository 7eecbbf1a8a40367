// The plans a person prints to buy and build the shelf (issue 26): A4 landscape pages of
//  1. the front view with the items, every plank numbered as in the cut list, and the overall
//     width and height and each horizontal plank's height dimensioned;
//  2. the cut list on the stock planks (one bar per stock plank, pieces in cutting order);
//  3. the hardware to buy and the assembly order.
// Each page is a list of lines, rectangles and texts in mm (origin top left), written as one SVG
// per page and as a single PDF (PDF 1.4, Helvetica, no compression: written here, same bytes on
// every run).
#pragma once
#include <string>
#include <vector>

#include "shelf/cutlist.h"
#include "shelf/plank.h"

namespace fab::shelf {

struct Shape {
    enum Kind { Line, Rect, Text } kind = Line;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // Line: ends; Rect: corners; Text: x0, y0 baseline
    std::string text;
    double size = 3.5;  // text height in mm
    bool fill = false;  // Rect: filled with `rgb` (outlined in black)
    double r = 0, g = 0, b = 0;
    bool middle = false;  // Text: centred on x0
};

struct PlanPage {
    double width = 297, height = 210;  // mm
    std::vector<Shape> shapes;
};

std::vector<PlanPage> shelf_plans(const Shelf& s, const CutList& cuts);
std::string page_svg(const PlanPage& page);
std::string plans_pdf(const std::vector<PlanPage>& pages);

}  // namespace fab::shelf
