// Editing a synthesised shelf with its topology kept (thesis 3.2.2): the library call behind
// `fabsynth shelf-edit` and the web page's plank drags.
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "shelf/dynamic_feasibility.h"
#include "shelf/plank.h"
#include "shelf/sag.h"

namespace fab::shelf {

struct Move {
    int plank = 0;
    int axis = 0;      // 0 x, 1 y, 2 z, 3 length
    double delta = 0;  // mm
};

// "PLANK.AXIS=DELTA", e.g. "3.x=40" or "0.length=-25"; throws InputError.
Move parse_move(const std::string& text);

struct EditResult {
    Shelf shelf;
    bool reached = false;         // every move applied in full
    bool feasible = false;        // the result passes assess() (always, when the input did)
    int dynamic_constraints = 0;  // added during Algorithm 9, discarded at the end
    int solves = 0;
    SagReport sag;        // of the edited shelf (a longer span may sag past the limit)
    int sag_pillars = 0;  // props added (edit_shelf with prop_sag only)
    double seconds = 0;
};

// Moves the given plank variables by delta; the other variables follow by least norm, and
// feasibility stops or redirects the move where it would break. The sag of the result is always
// checked; with `prop_sag` (an edit that is over, not each step of a drag, whose topology must
// stay) spans past the limit also get props (prop_sagging_spans). Throws InputError on a plank
// id out of range.
EditResult edit_shelf(const Shelf& s, const std::vector<Move>& moves, const DynamicParams& p = {},
                      bool prop_sag = false);

// The same on shelf.json documents (what the web page sends and gets back): {"shelf": {...},
// "reached", "feasible", "dynamic_constraints", "sag": {spans, ok, worst_ratio}, "sag_pillars",
// "seconds"}. Throws InputError naming `file`.
Json edit_shelf_json(const Json& shelf, const std::vector<Move>& moves,
                     const std::string& file = "shelf.json", const DynamicParams& p = {},
                     bool prop_sag = false);

}  // namespace fab::shelf
