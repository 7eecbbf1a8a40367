// Sag (shelf/sag.h): the reported deflection against the beam formulas computed here, and props
// under a plank loaded past its limit.
#include "shelf/sag.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "shelf/assembly.h"
#include "shelf/feasibility.h"
#include "shelf/search.h"
#include "shelf/shelf_check.h"
#include "shelf/synthesis.h"

using namespace fab::shelf;

namespace {

// One box on a plank with a vertical flush under each end (the naive shelf), no room.
Shelf one_plank(double length, double mass_kg, const char* material) {
    std::string text = R"({"material": ")" + std::string(material) + R"(", "items": [
        {"name": "books", "min": [0, 0, 600], "max": [)" +
                       std::to_string(length) + R"(, 200, 900], "mass_kg": )" +
                       std::to_string(mass_kg) + "}]}";
    return naive_shelf(parse_spec(fab::Json::parse(text), "inline"));
}

const SpanSag& main_span(const SagReport& r) {
    for (const SpanSag& s : r.spans)
        if (!s.cantilever) return s;
    throw std::runtime_error("no span");
}

}  // namespace

TEST(Sag, MaterialsHaveTheirModuliAndSpecsReadThem) {
    Material m;
    ASSERT_TRUE(default_material("mdf", m));
    EXPECT_EQ(m.modulus_mpa, 3000);
    ASSERT_TRUE(default_material("birch_plywood", m));
    EXPECT_EQ(m.density, 0.68);
    EXPECT_FALSE(default_material("balsa", m));
    Spec s = parse_spec(fab::Json::parse(R"({"material": {"name": "oak", "modulus_mpa": 11000,
        "density": 0.7, "limit_ratio": 600}, "items": [{"min": [0,0,400], "max": [300,200,600]}]})"),
                        "inline");
    EXPECT_EQ(s.material.modulus_mpa, 11000);
    EXPECT_EQ(s.wood_density, 0.7);
    EXPECT_THROW(parse_spec(fab::Json::parse(R"({"material": "balsa", "items": [{"min": [0,0,400],
        "max": [300,200,600]}]})"),
                            "inline"),
                 fab::InputError);
}

// An 18 x 250 mm pine plank 1200 mm long under 25 kg of books over its whole length, on two
// 18 mm verticals flush under its ends: span L = 1182 mm between their centres, overhang a = 9 mm
// each side, uniform load w (books + wood) over the whole length. Midspan deflection of a beam
// overhanging both supports: w L^2 (5 L^2 - 24 a^2) / (384 E I).
TEST(Sag, DeflectionMatchesTheBeamFormula) {
    Shelf s = one_plank(1200, 25, "pine");
    SagReport r = check_sag(s, s.material);
    const SpanSag& sp = main_span(r);
    const double L = 1182, a = 9, E = 9000, I = 250 * std::pow(18.0, 3) / 12;
    const double wood_kg = 1200 * 250 * 18 * 0.5e-6;
    const double w = (25 + wood_kg) * 9.81 / 1200;  // N/mm
    const double expected = w * L * L * (5 * L * L - 24 * a * a) / (384 * E * I);
    EXPECT_NEAR(sp.span(), L, 1e-9);
    EXPECT_NEAR(sp.deflection_mm, expected, 0.01 * expected);
    EXPECT_NEAR(sp.allowed_mm, L / 360, 1e-9);
    EXPECT_NEAR(sp.load_kg, (25 + wood_kg) * L / 1200, 0.02 * 25);
    EXPECT_FALSE(sp.ok());  // 3.8 mm > 3.3 mm: 25 kg sags a 1.2 m pine plank past span/360
}

TEST(Sag, DeflectionIsLinearInTheLoad) {
    Shelf s = one_plank(800, 10, "mdf");
    SagReport before = check_sag(s, s.material);
    s.items[0].mass_kg = 20;
    SagReport after = check_sag(s, s.material);
    double wood = 800 * 250 * 18 * 0.75e-6;
    double d1 = main_span(before).deflection_mm, d2 = main_span(after).deflection_mm;
    EXPECT_NEAR(d2 / d1, (20 + wood) / (10 + wood), 1e-3);
}

// The upper plank stands on the lower one through a vertical: the lower plank carries its own
// box and wood, that vertical's wood and the upper plank's reaction at it (lever rule on the
// upper plank's two supports, computed here); the upper plank carries its box and wood.
TEST(Sag, LoadsFlowDownThroughVerticals) {
    Spec spec = parse_spec(fab::Json::parse(R"({"items": [
        {"name": "low", "min": [0, 0, 400], "max": [800, 200, 700], "mass_kg": 12},
        {"name": "high", "min": [0, 0, 900], "max": [600, 200, 1000], "mass_kg": 7}]})"),
                           "inline");
    Shelf s = synthesize(spec);
    int low = s.item_plank[0], high = s.item_plank[1];
    ASSERT_NE(low, high);
    auto kg = [&](int i) {
        return plank_box(s.planks[i], s.plank).volume() * s.wood_density * 1e-6;
    };
    std::vector<int> under_high;
    for (const Joint& j : s.joints)
        if (j.kind == JointKind::Rest && j.upper == high) under_high.push_back(j.lower);
    ASSERT_EQ(under_high.size(), 2u);
    // Lever rule on the upper plank: the box's and the plank's weight at their centres.
    const double x0 = s.planks[under_high[0]].center.x, x1 = s.planks[under_high[1]].center.x;
    auto reaction_at = [&](int k) {
        double far = k == 0 ? x1 : x0, near = k == 0 ? x0 : x1;
        return (7 * (far - 300) + kg(high) * (far - s.planks[high].center.x)) / (far - near);
    };
    double expected_low = 12 + kg(low);
    int on_low_verticals = 0;
    for (int k = 0; k < 2; ++k)
        for (const Joint& j : s.joints)
            if (j.kind == JointKind::Stand && j.upper == under_high[k] && j.lower == low) {
                expected_low += kg(under_high[k]) + reaction_at(k);
                ++on_low_verticals;
            }
    ASSERT_GE(on_low_verticals, 1);
    double on_low = 0, on_high = 0;
    for (const SpanSag& sp : check_sag(s, s.material).spans) {
        if (sp.plank == low) on_low += sp.load_kg;
        if (sp.plank == high) on_high += sp.load_kg;
    }
    EXPECT_NEAR(on_high, 7 + kg(high), 1e-6);
    EXPECT_NEAR(on_low, expected_low, 0.15);
}

TEST(Sag, OverloadedPlankGetsAPillarAndThenPasses) {
    Shelf s = one_plank(1500, 60, "mdf");
    ASSERT_FALSE(check_sag(s, s.material).ok);
    size_t planks = s.planks.size();
    int left = -1;
    int added = add_sag_pillars(s, s.material, 20, &left);
    EXPECT_GE(added, 1);
    EXPECT_EQ(left, 0);
    EXPECT_EQ(s.planks.size(), planks + size_t(added));
    SagReport r = check_sag(s, s.material);
    EXPECT_TRUE(r.ok);
    for (const SpanSag& sp : r.spans) EXPECT_LT(sp.span(), 1500 - 18);
    EXPECT_EQ(shelf_check::check(s), "");
    EXPECT_TRUE(assess(s).feasible) << assess(s).first_problem;
}

TEST(Sag, NoColumnNoPillarAndTheSpanIsReported) {
    // A box under the whole plank leaves no clear column: the span stays and is reported.
    Spec spec = parse_spec(fab::Json::parse(R"({"material": "mdf", "items": [
        {"name": "books", "min": [0, 0, 600], "max": [1500, 200, 900], "mass_kg": 60},
        {"name": "chest", "min": [40, 0, 100], "max": [1460, 240, 560]}]})"),
                           "inline");
    SearchResult r = synthesize_complete(spec);
    ASSERT_TRUE(r.found()) << r.reason;
    SagReport sag = check_sag(r.shelf, r.shelf.material);
    EXPECT_EQ(r.sag_failing > 0, !sag.ok);
    EXPECT_EQ(shelf_check::check(r.shelf), "");
}

// Hardware: 2 screws and 2 dowels per rest or stand joint, 2 screws per butt, 2 felt pads per
// pillar foot; assembly: every plank after what it stands or rests on, each plank once.
TEST(Assembly, HardwarePerJointAndPlanksAfterTheirSupports) {
    Shelf s = synthesize(parse_spec(fab::Json::parse(R"({"items": [
        {"name": "low", "min": [0, 0, 400], "max": [800, 200, 700]},
        {"name": "high", "min": [0, 0, 900], "max": [600, 200, 1000]}]})"),
                                    "inline"));
    int rest = 0, stand_plank = 0, stand_floor = 0, butt = 0;
    for (const Joint& j : s.joints) {
        rest += j.kind == JointKind::Rest;
        butt += j.kind == JointKind::Butt;
        if (j.kind == JointKind::Stand) (j.lower < 0 ? stand_floor : stand_plank)++;
    }
    Hardware h = shelf_hardware(s);
    EXPECT_EQ(h.screws_4x50, 2 * (rest + stand_plank + butt));
    EXPECT_EQ(h.dowels_8x40, 2 * (rest + stand_plank));
    EXPECT_EQ(h.felt_pads, 2 * stand_floor);
    std::vector<AssemblyStep> order = assembly_order(s);
    ASSERT_EQ(order.size(), s.planks.size());
    std::vector<int> at(s.planks.size(), -1);
    for (size_t k = 0; k < order.size(); ++k) at[order[k].plank] = int(k);
    for (int a : at) EXPECT_GE(a, 0);
    for (const Joint& j : s.joints)
        if ((j.kind == JointKind::Stand || j.kind == JointKind::Rest) && j.lower >= 0) {
            EXPECT_LT(at[j.lower], at[j.upper]);
        }
}
