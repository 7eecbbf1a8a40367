// The state shared by the design-exploration steps of one thread (thesis 2.2.3.1): the design
// function D, its rasterisation at the layout resolution (cached per part), the boards, the
// docking order and the random stream. GrowParts, ShrinkParts, ImproveDesign work on it.
#pragma once
#include <vector>

#include "furniture/deadline.h"
#include "furniture/design.h"
#include "furniture/docking.h"
#include "furniture/joints.h"
#include "furniture/random.h"
#include "furniture/slide.h"

namespace fab::furniture {

struct ExplorationParams {
    double pixel = 0.5;                                 // mm per pixel (--resolution)
    std::vector<double> orientations{0, 90, 180, 270};  // o in {0, pi/2, pi, -pi/2}
    DockingParams docking;
    SlideParams slide;           // N = 4
    int improve_iterations = 4;  // N of Algorithm 3
    int max_grow_steps = 400;    // safety bound on one part's growth loop
    int grow_passes = 3;         // bound on the "while improvement" loop of Algorithm 5
    bool accelerate = true;      // grow steps double while wastage keeps dropping (1, 2, 4 px ...)
    // The parts are packed as they are cut: with their joints (tabs grow outlines) and, when
    // kerf > 0, offset by half the kerf, so the optimised layout is the cutting plan.
    JointParams joints{JointKind::None};
    double kerf = 0;  // mm
};

struct DesignState {
    std::vector<double> x;
    Layout layout;
    double wastage() const { return layout.wastage(); }
};

class Explorer {
  public:
    Explorer(const DesignModel& model, const std::vector<Board>& boards,
             const ExplorationParams& params, std::vector<int> order, Rng rng);

    const DesignModel& model;
    std::vector<int> free;
    std::vector<Board> boards;
    const ExplorationParams& params;
    std::vector<int> order;
    Rng rng;
    long dockings = 0, slides = 0;
    Deadline deadline;  // the design steps end with what they hold once it has passed

    // D(X) as cut (joints added for the current X), rasterised; bitmaps are cached by outline,
    // so parts whose cut outline did not change (or comes back) are not rasterised again.
    const std::vector<PartRasters>& rasters(const std::vector<double>& x);
    // The design last passed to rasters(): D(X) and its joints (outlines without kerf, drill
    // marks).
    const std::vector<PartGeometry>& geometry() const { return geometry_; }
    const JointedParts& joints() const { return joints_; }
    Layout dock(const std::vector<double>& x);
    Layout slide(const Layout& l, const std::vector<double>& x);
    // Material-space size index (2 part + axis, axis 0 along the board's x) to the index of the
    // same size in the part's plane, given the part's orientation in `l`.
    int plane_size(const Layout& l, int material_size) const;

  private:
    std::vector<PartGeometry> geometry_;  // D(X) of the last call
    JointedParts joints_;
    std::vector<PartRasters> rasters_;
    std::vector<Paths> packed_;  // the outline each of rasters_ was made from
    struct CacheEntry {
        Paths outline;
        PartRasters rasters;
    };
    std::vector<CacheEntry> cache_;  // most recent last, bounded
    const PartRasters& rasterized(const Paths& outline);
};

}  // namespace fab::furniture
