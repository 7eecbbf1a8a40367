// Ordering of print paths by the inclusion tree of zones and paths (thesis 1.4.3).
// Zones are the regions of the slice plane separated by cyclic print paths, found by flood fill
// in an image of the slice; the tree alternates zone and path nodes with the outermost zone at
// the root; open (infill) paths hang under the zone they fill. Children are printed by
// decreasing length and the tree is traversed in post-order: innermost first.
#pragma once
#include <vector>

#include "slicer/cleancolor/types.h"

namespace fab::cleancolor {

struct InclusionParams {
    double resolution = 0.2;  // mm per pixel of the slice image (thesis: 0.05)
};

struct InclusionNode {
    bool zone = true;
    int stroke = -1;  // path nodes: index into the strokes
    int parent = -1;
    std::vector<int> children;  // in print order (decreasing length)
};

struct InclusionTree {
    std::vector<InclusionNode> nodes;  // nodes[0] is the root zone
    std::vector<int> order;            // stroke indices in print order (post-order)
};

// The slice image's buffer, reused from one layer to the next (one per thread).
struct InclusionScratch {
    std::vector<int> label;
};

InclusionTree inclusion_tree(const std::vector<Stroke>& strokes, const InclusionParams& params = {},
                             InclusionScratch* scratch = nullptr);

// Polyline length (closed adds the closing segment).
double stroke_length(const Stroke& s);

}  // namespace fab::cleancolor
