// The cut list: every plank cut from stock planks of the hardware store (1D cutting stock with
// saw kerf). First-fit decreasing, then an exact branch and bound when the case is small enough.
#pragma once
#include <string>
#include <vector>

#include "shelf/plank.h"

namespace fab::shelf {

struct CutPiece {
    int plank = 0;  // plank id
    double length = 0;
};

struct StockBar {
    std::vector<int> pieces;  // indices into CutList::pieces, in cutting order
};

struct CutParams {
    int exact_max_pieces = 40;    // branch and bound only up to this many pieces
    long node_limit = 2'000'000;  // and this many search nodes
};

struct CutList {
    std::vector<CutPiece> pieces;
    std::vector<StockBar> bars;
    Stock stock;
    bool optimal = false;  // proven optimal (search finished or FFD met the lower bound)
    int lower_bound = 0;
    double waste_percent() const;
    double offset(int bar, int k) const;  // where the k-th piece of a bar starts (mm)
};

// Packs pieces into stock bars: a bar holds pieces whose lengths plus one kerf between each
// fit its length. Throws InputError naming a piece longer than the stock.
CutList cut_pieces(const std::vector<CutPiece>& pieces, const Stock& stock,
                   const CutParams& p = {});
CutList shelf_cut_list(const Shelf& s, const CutParams& p = {});

std::string cutlist_csv(const CutList& c);
std::string cutlist_svg(const CutList& c);

}  // namespace fab::shelf
