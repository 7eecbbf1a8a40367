// Editing a synthesised shelf with its topology kept (thesis 3.2.2): the library call behind
// `fabsynth shelf-edit` and the web page's plank drags.
#pragma once
#include <string>
#include <vector>

#include "core/json_io.h"
#include "shelf/dynamic_feasibility.h"
#include "shelf/plank.h"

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
    double seconds = 0;
};

// Moves the given plank variables by delta; the other variables follow by least norm, and
// feasibility stops or redirects the move where it would break. Throws InputError on a plank id
// out of range.
EditResult edit_shelf(const Shelf& s, const std::vector<Move>& moves, const DynamicParams& p = {});

// The same on shelf.json documents (what the web page sends and gets back): {"shelf": {...},
// "reached", "feasible", "dynamic_constraints", "seconds"}. Throws InputError naming `file`.
Json edit_shelf_json(const Json& shelf, const std::vector<Move>& moves,
                     const std::string& file = "shelf.json", const DynamicParams& p = {});

}  // namespace fab::shelf
