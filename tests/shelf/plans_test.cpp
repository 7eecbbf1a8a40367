// The printable plans (shelf/plans.h): the PDF's cross-reference table points at its objects and
// it has one page per plan page; the front view dimensions the shelf's overall width and height;
// the cut list page has a bar per stock plank and a piece per plank; the build page counts the
// hardware of shelf_hardware and an assembly step per plank; same shelf, same bytes.
#include "shelf/plans.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/json_io.h"
#include "shelf/assembly.h"
#include "shelf/cutlist.h"
#include "shelf/spec.h"
#include "shelf/synthesis.h"

using namespace fab::shelf;

namespace {

Shelf books() {
    return synthesize(parse_spec(fab::Json::parse(R"({"items": [
        {"name": "novels", "min": [0, 0, 400], "max": [600, 200, 700]},
        {"name": "atlas", "min": [700, 0, 400], "max": [1100, 240, 650]},
        {"name": "albums", "min": [100, 0, 1000], "max": [900, 220, 1300]}]})"),
                                 "inline"));
}

int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
}

bool has_text(const PlanPage& p, const std::string& t) {
    for (const Shape& s : p.shapes)
        if (s.kind == Shape::Text && s.text.find(t) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(Plans, PdfIsWellFormedWithOnePagePerPlanPage) {
    Shelf s = books();
    CutList cuts = shelf_cut_list(s);
    std::vector<PlanPage> pages = shelf_plans(s, cuts);
    ASSERT_EQ(pages.size(), 3u);
    std::string pdf = plans_pdf(pages);
    ASSERT_EQ(pdf.rfind("%PDF-1.4\n", 0), 0u);
    EXPECT_EQ(count(pdf, "/Type /Page "), 3);
    // Every xref entry gives the byte offset of "N 0 obj".
    size_t xref = pdf.find("\nxref\n");
    ASSERT_NE(xref, std::string::npos);
    size_t start = std::stoul(pdf.substr(pdf.find("startxref\n") + 10));
    EXPECT_EQ(start, xref + 1);
    int objects = 0;
    std::sscanf(pdf.c_str() + xref + 6, "0 %d", &objects);
    ASSERT_EQ(objects, 1 + 3 + 2 * 3);
    size_t line = pdf.find("65535 f \n", xref) + 9;
    for (int k = 1; k < objects; ++k, line += 20) {
        size_t off = std::stoul(pdf.substr(line, 10));
        EXPECT_EQ(pdf.compare(off, std::to_string(k).size() + 6, std::to_string(k) + " 0 obj"), 0)
            << k;
    }
    // Each content stream's /Length is its size.
    for (size_t at = pdf.find("/Length "); at != std::string::npos;
         at = pdf.find("/Length ", at + 1)) {
        size_t len = std::stoul(pdf.substr(at + 8));
        size_t body = pdf.find("stream\n", at) + 7;
        EXPECT_EQ(pdf.compare(body + len, 9, "endstream"), 0);
    }
    EXPECT_EQ(pdf, plans_pdf(shelf_plans(books(), shelf_cut_list(books()))));
}

TEST(Plans, PagesShowDimensionsCutsHardwareAndOrder) {
    Shelf s = books();
    CutList cuts = shelf_cut_list(s);
    std::vector<PlanPage> pages = shelf_plans(s, cuts);
    Box all{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
    for (const Plank& p : s.planks) {
        Box b = plank_box(p, s.plank);
        for (int k = 0; k < 3; ++k)
            all.min[k] = std::min(all.min[k], b.min[k]),
            all.max[k] = std::max(all.max[k], b.max[k]);
    }
    char w[32], h[32];
    std::snprintf(w, sizeof w, "%.0f", all.max.x - all.min.x);
    std::snprintf(h, sizeof h, "%.0f", all.max.z);
    EXPECT_TRUE(has_text(pages[0], w)) << w;
    EXPECT_TRUE(has_text(pages[0], h)) << h;
    for (const Plank& p : s.planks) {
        std::string label = "p";
        label += std::to_string(p.id);  // appended: GCC 12 warns falsely on "p" + to_string
        EXPECT_TRUE(has_text(pages[0], label)) << label;
    }
    int bars = 0, pieces = 0;
    for (const Shape& sh : pages[1].shapes) {
        bars += sh.kind == Shape::Rect && !sh.fill;
        pieces += sh.kind == Shape::Rect && sh.fill;
    }
    EXPECT_EQ(bars, int(cuts.bars.size()));
    EXPECT_EQ(pieces, int(s.planks.size()));
    Hardware hw = shelf_hardware(s);
    EXPECT_TRUE(has_text(pages[2], std::to_string(hw.screws_4x50) + " wood screws"));
    std::string last_step = std::to_string(s.planks.size());
    last_step += ". p";
    EXPECT_TRUE(has_text(pages[2], last_step));
    std::string svg = page_svg(pages[0]);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_EQ(count(svg, "<rect"), 1 + int(s.items.size() + s.planks.size()));
}
