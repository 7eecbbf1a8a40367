// Cut list on stock planks: kerf accounting, exact optimum where first-fit decreasing is not.
#include "shelf/cutlist.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"

using namespace fab::shelf;

namespace {
std::vector<CutPiece> pieces(std::initializer_list<double> lengths) {
    std::vector<CutPiece> out;
    int id = 0;
    for (double l : lengths) out.push_back({id++, l});
    return out;
}
}  // namespace

TEST(CutList, BranchAndBoundBeatsFirstFitDecreasing) {
    // First-fit decreasing needs 4 bars of 1000 mm for these (total 2811 mm); the search finds 3
    // and proves it optimal (3 is the lower bound).
    CutList c = cut_pieces(pieces({481, 268, 227, 507, 460, 256, 289, 323}), {1000, 0});
    EXPECT_EQ(c.bars.size(), 3u);
    EXPECT_TRUE(c.optimal);
    EXPECT_EQ(c.lower_bound, 3);
    CutList ffd_only =
        cut_pieces(pieces({481, 268, 227, 507, 460, 256, 289, 323}), {1000, 0}, {0, 0});
    EXPECT_EQ(ffd_only.bars.size(), 4u);
    EXPECT_FALSE(ffd_only.optimal);
    for (const StockBar& b : c.bars) {
        double used = 0;
        for (int i : b.pieces) used += c.pieces[i].length;
        EXPECT_LE(used, 1000.0);
    }
    EXPECT_NEAR(c.waste_percent(), 100.0 * (3000 - 2811) / 3000.0, 1e-9);
}

TEST(CutList, KerfBetweenPiecesOnly) {
    EXPECT_EQ(cut_pieces(pieces({500, 497}), {1000, 3}).bars.size(), 1u);  // 500 + 3 + 497 = 1000
    EXPECT_EQ(cut_pieces(pieces({500, 498}), {1000, 3}).bars.size(), 2u);
    CutList c = cut_pieces(pieces({500, 497}), {1000, 3});
    EXPECT_DOUBLE_EQ(c.offset(0, 1), 503.0);
}

TEST(CutList, TooLongPieceIsAnInputError) {
    EXPECT_THROW(cut_pieces(pieces({1200}), {1000, 3}), fab::InputError);
}

TEST(CutList, CsvAndSvgListEveryPiece) {
    CutList c = cut_pieces(pieces({700, 600, 500}), {1000, 3});
    std::string csv = cutlist_csv(c);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
    std::string svg = cutlist_svg(c);
    EXPECT_NE(svg.find("width=\""), std::string::npos);
    EXPECT_NE(svg.find("mm\""), std::string::npos);
    EXPECT_EQ(c.bars.size(), 3u);  // 600 + 3 + 500 > 1000: no two of them share a bar
}
