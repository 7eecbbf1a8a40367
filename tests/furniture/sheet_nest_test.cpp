// Parts from DXF and SVG text (areas against closed forms, units, holes, chained pieces, hostile
// input) and sheet nesting (exact check of every layout on seeded random part sets; part-in-part
// where only the hole holds the small parts; a part no sheet holds).
#include "furniture/sheet_nest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "furniture/part_import.h"
#include "furniture/random.h"

using namespace fab;
using namespace fab::furniture;

namespace {

std::string dxf(const std::string& entities, int units = 4) {
    return "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n" + std::to_string(units) +
           "\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities + "0\nENDSEC\n0\nEOF\n";
}

std::string line(double x0, double y0, double x1, double y1) {
    return "0\nLINE\n8\nL\n10\n" + std::to_string(x0) + "\n20\n" + std::to_string(y0) + "\n11\n" +
           std::to_string(x1) + "\n21\n" + std::to_string(y1) + "\n";
}

std::string circle(double x, double y, double r) {
    return "0\nCIRCLE\n8\nL\n10\n" + std::to_string(x) + "\n20\n" + std::to_string(y) + "\n40\n" +
           std::to_string(r) + "\n";
}

std::string arc(double x, double y, double r, double a0, double a1) {
    return "0\nARC\n8\nL\n10\n" + std::to_string(x) + "\n20\n" + std::to_string(y) + "\n40\n" +
           std::to_string(r) + "\n50\n" + std::to_string(a0) + "\n51\n" + std::to_string(a1) + "\n";
}

}  // namespace

TEST(PartImport, DxfChainsLinesAndArcsAndNestsHoles) {
    // A 100 x 40 slot with round ends (lines + arcs, drawn in any direction) and a hole.
    const std::string e = line(0, 0, 100, 0) + arc(100, 20, 20, 270, 90) + line(0, 40, 100, 40) +
                          arc(0, 20, 20, 90, 270) + circle(50, 20, 10);
    const auto parts = parse_dxf_parts(dxf(e), "slot.dxf");
    ASSERT_EQ(parts.size(), 1u);
    ASSERT_EQ(parts[0].shape.size(), 2u);
    const double want = 100 * 40 + kPi * 20 * 20 - kPi * 10 * 10;
    EXPECT_NEAR(area(parts[0].shape), want, 2e-3 * want);
    EXPECT_TRUE(is_ccw(parts[0].shape[0]));
    EXPECT_FALSE(is_ccw(parts[0].shape[1]));
}

TEST(PartImport, DxfUnitsAndBulgesAndPartInsideAHole) {
    // Inches: a 2 in square with a 1 in square hole holding a 0.5 in disc (bulged polyline).
    const std::string sq =
        "0\nLWPOLYLINE\n8\nL\n90\n4\n70\n1\n10\n0\n20\n0\n10\n2\n20\n0\n10\n2\n20\n2\n10\n0\n20\n2"
        "\n";
    const std::string hole =
        "0\nLWPOLYLINE\n8\nL\n90\n4\n70\n1\n10\n0.5\n20\n0.5\n10\n1.5\n20\n0.5\n10\n1.5\n20\n1."
        "5\n10\n0.5\n20\n1.5\n";
    const std::string disc =
        "0\nLWPOLYLINE\n8\nL\n90\n2\n70\n1\n10\n0.75\n20\n1\n42\n1\n10\n1.25\n20\n1\n42\n1\n";
    const auto parts = parse_dxf_parts(dxf(sq + hole + disc, 1), "in.dxf");
    ASSERT_EQ(parts.size(), 2u);
    const double in2 = 25.4 * 25.4;
    EXPECT_NEAR(area(parts[0].shape), 3 * in2, 1e-6 * in2);
    // Chords inside the arc: short of the disc by at most the perimeter times the tolerance.
    const double r = 0.25 * 25.4;
    EXPECT_LT(area(parts[1].shape), kPi * r * r);
    EXPECT_GT(area(parts[1].shape), kPi * r * r - 2 * kPi * r * ImportParams{}.tolerance);
}

TEST(PartImport, SvgUnitsTransformsAndPaths) {
    // 100 mm wide over a 1000-unit viewBox: 0.1 mm per unit; y turned up.
    const std::string svg =
        "<svg xmlns='http://www.w3.org/2000/svg' width='100mm' height='50mm' viewBox='0 0 1000 "
        "500'>"
        "<g transform='translate(100 50)'><rect x='0' y='0' width='400' height='200'/>"
        "<path d='M 200 50 a 50 50 0 1 0 0.001 0 z'/></g>"
        "<circle cx='800' cy='250' r='100'/>"
        "<path d='M600 400 C 650 450, 750 450, 800 400 L 800 480 H 600 Z'/></svg>";
    const auto parts = parse_svg_parts(svg, "a.svg");
    ASSERT_EQ(parts.size(), 3u);
    double total = 0;
    for (const ImportedPart& p : parts) total += area(p.shape);
    // rect 40 x 20 mm less a disc of 5 mm radius; disc of 10 mm; the curved shape: 20 x 8 mm
    // less the cubic's cap (integrated numerically: 52.5 mm²).
    const double want = 40 * 20 - kPi * 25 + kPi * 100 + (20 * 8 - 52.5);
    EXPECT_NEAR(total, want, 5e-3 * want);
    const auto px = parse_svg_parts("<svg><rect width='96' height='96'/></svg>", "px.svg");
    EXPECT_NEAR(area(px[0].shape), 25.4 * 25.4, 1e-6);  // 96 px = 1 in
}

TEST(PartImport, HostileInputIsOneInputError) {
    auto message = [](auto f) {
        try {
            f();
        } catch (const InputError& e) {
            return e.line();
        }
        return std::string("no error");
    };
    EXPECT_NE(message([] {
                  parse_dxf_parts(dxf(line(0, 0, 10, 0) + line(10, 0, 10, 10)), "o.dxf");
              }).find("o.dxf: open contour"),
              std::string::npos);
    EXPECT_NE(message([] { parse_dxf_parts("garbage\n", "g.dxf"); }).find("g.dxf"),
              std::string::npos);
    EXPECT_NE(message([] { parse_dxf_parts(dxf("", 99), "u.dxf"); }).find("$INSUNITS"),
              std::string::npos);
    EXPECT_NE(message([] {
                  parse_svg_parts("<svg><path d='M 0 0 L 10'/></svg>", "p.svg");
              }).find("p.svg"),
              std::string::npos);
    EXPECT_NE(message([] { parse_svg_parts("<svg><g></svg>", "t.svg"); }).find("t.svg"),
              std::string::npos);
    EXPECT_NE(message([] { parse_dxf_parts(dxf(line(0, 0, 1, 1)), "d.dxf"); }).find("open contour"),
              std::string::npos);
    SheetPart big{"big", "big.dxf", {rectangle({0, 0}, {700, 10})}, 1, {0, 90}};
    EXPECT_NE(message([&] {
                  check_sheet_parts({big}, {{600, 400, -1}}, {});
              }).find("big.dxf: part 'big'"),
              std::string::npos);
}

TEST(SheetNest, SmallPartsGoInsideTheHoleWhenNothingElseHoldsThem) {
    // A frame as large as the sheet: the four squares fit only in its hole.
    SheetPart frame{"frame",
                    "",
                    {rectangle({0, 0}, {100, 100}), reversed(rectangle({10, 10}, {90, 90}))},
                    1,
                    {0}};
    SheetPart square{"square", "", {rectangle({0, 0}, {35, 35})}, 4, {0, 90}};
    SheetParams p;
    p.spacing = 2;
    p.max_orders = 5;
    const SheetLayout l = nest_sheets({frame, square}, {{100, 100, -1}}, p);
    EXPECT_EQ(l.sheets.size(), 1u);
    int inside = 0;
    for (const SheetPlacement& pl : l.placements) inside += pl.host >= 0;
    EXPECT_EQ(inside, 4);
    EXPECT_TRUE(check_sheet_layout({frame, square}, {{100, 100, -1}}, l, p).ok());
    p.part_in_part = false;  // without it, each square needs a sheet of its own... or two
    EXPECT_GT(nest_sheets({frame, square}, {{100, 100, -1}}, p).sheets.size(), 1u);
}

TEST(SheetNest, SeededRandomPartSetsGiveExactLayouts) {
    Rng rng(2026);
    for (int trial = 0; trial < 40; ++trial) {
        std::vector<SheetPart> parts;
        const int kinds = 1 + rng.below(5);
        for (int k = 0; k < kinds; ++k) {
            // Star-like polygons, some with a hole.
            const int n = 3 + rng.below(8);
            const double r = 10 + 60 * rng.uniform();
            Path ring;
            for (int i = 0; i < n; ++i) {
                const double a = 2 * kPi * i / n, rr = r * (0.5 + 0.5 * rng.uniform());
                ring.push_back({rr * std::cos(a), rr * std::sin(a)});
            }
            SheetPart part{std::to_string(k), "", {ring}, 1 + rng.below(4), {0, 90, 180, 270}};
            if (rng.below(3) == 0) part.shape.push_back(reversed(circle({0, 0}, 0.2 * r, 12)));
            parts.push_back(part);
        }
        SheetParams p;
        p.spacing = rng.below(2) ? 0 : 1.5;
        p.margin = rng.below(2) ? 0 : 3;
        p.max_orders = 3;
        p.seed = std::uint64_t(trial);
        if (trial % 8 == 0) p.max_orders = -1, p.seconds = 1;  // the strip engine runs on the clock
        const std::vector<SheetKind> sheets{
            {200 + 100 * rng.uniform(), 150 + 50 * rng.uniform(), -1}};
        const SheetLayout l = nest_sheets(parts, sheets, p);
        const SheetCheck c = check_sheet_layout(parts, sheets, l, p);
        EXPECT_TRUE(c.ok()) << "trial " << trial << ": " << c.overlapping_pairs << " overlaps, "
                            << c.too_close_pairs << " too close, " << c.outside << " outside, "
                            << c.missing << " missing";
        EXPECT_GE(int(l.sheets.size()), sheets_by_area(parts, sheets));
    }
}

TEST(SheetNest, SameSeedSameLayout) {
    SheetPart a{"a", "", {rectangle({0, 0}, {50, 30})}, 7, {0, 90}};
    SheetPart b{"b", "", {circle({0, 0}, 20, 24)}, 5, {0}};
    SheetParams p;
    p.max_orders = 20;
    const SheetLayout x = nest_sheets({a, b}, {{150, 100, -1}}, p),
                      y = nest_sheets({a, b}, {{150, 100, -1}}, p);
    ASSERT_EQ(x.placements.size(), y.placements.size());
    for (size_t k = 0; k < x.placements.size(); ++k) {
        EXPECT_EQ(x.placements[k].translation.x, y.placements[k].translation.x);
        EXPECT_EQ(x.placements[k].translation.y, y.placements[k].translation.y);
        EXPECT_EQ(x.placements[k].sheet, y.placements[k].sheet);
    }
}
