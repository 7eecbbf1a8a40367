// Algorithm 9 (thesis 3.2.2, DynamicFeasibilityConstraints): apply the user's edit by least-norm
// solves under the synthesis constraints; when the result breaks a feasibility condition, find
// the first violation along the change by bisection on alpha, freeze the condition about to be
// broken into an equality (e.g. keep the plank touching the box it would enter), recurse from
// there, and drop every constraint added this way at the end.
#pragma once
#include <vector>

#include "shelf/feasibility.h"
#include "shelf/plank.h"

namespace fab::shelf {

struct DynamicParams {
    FeasibilityParams feasibility;
    double epsilon_mm = 0.01;  // bisection stops when the bracket moves planks less than this
    double sample_mm = 9;  // coarse scan step before bisecting; never more than half the thinnest
                           // plank, item or zone, so no obstacle is skipped over
    int max_rounds = 40;   // recursion depth (dynamic constraints added)
};

struct DynamicResult {
    std::vector<double> u;        // the new U(S), always feasible when the start was
    bool reached = false;         // the edit rows hold exactly
    bool start_feasible = false;  // the shelf was feasible before the edit
    int dynamic_constraints = 0;  // added (and discarded) along the way
    int rounds = 0;
    int solves = 0;
};

// `edit_rows` are the user's edits as equalities (e.g. U[4 i] = x0 + delta).
DynamicResult dynamic_feasibility(const Shelf& s, const std::vector<LinearConstraint>& edit_rows,
                                  const DynamicParams& p = {});

}  // namespace fab::shelf
