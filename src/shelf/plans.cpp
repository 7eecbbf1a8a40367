#include "shelf/plans.h"

#include <algorithm>
#include <cstdio>

#include "shelf/assembly.h"
#include "shelf/synthesis.h"

namespace fab::shelf {
namespace {

constexpr double kMargin = 15;  // mm of paper around the drawing

// "p" + id, appended (GCC 12 warns falsely on "literal" + std::to_string).
std::string plank_label(int id) {
    std::string s = "p";
    s += std::to_string(id);
    return s;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

void text(PlanPage& pg, double x, double y, const std::string& t, double size = 3.5,
          bool middle = false) {
    Shape s;
    s.kind = Shape::Text;
    s.x0 = x, s.y0 = y, s.text = t, s.size = size, s.middle = middle;
    pg.shapes.push_back(s);
}

void line(PlanPage& pg, double x0, double y0, double x1, double y1) {
    Shape s;
    s.x0 = x0, s.y0 = y0, s.x1 = x1, s.y1 = y1;
    pg.shapes.push_back(s);
}

void rect(PlanPage& pg, double x0, double y0, double x1, double y1, double r, double g, double b) {
    Shape s;
    s.kind = Shape::Rect;
    s.x0 = x0, s.y0 = y0, s.x1 = x1, s.y1 = y1, s.fill = true, s.r = r, s.g = g, s.b = b;
    pg.shapes.push_back(s);
}

// A dimension line between two points with its length written beside it.
void dimension(PlanPage& pg, double x0, double y0, double x1, double y1, const std::string& t) {
    line(pg, x0, y0, x1, y1);
    bool horizontal = std::abs(y1 - y0) < std::abs(x1 - x0);
    double tx = horizontal ? 0 : 1.5, ty = horizontal ? 1.5 : 0;
    line(pg, x0 - ty, y0 - tx, x0 + ty, y0 + tx);
    line(pg, x1 - ty, y1 - tx, x1 + ty, y1 + tx);
    text(pg, (x0 + x1) / 2 + (horizontal ? 0 : 2), (y0 + y1) / 2 + (horizontal ? -1.5 : 1), t, 3,
         horizontal);
}

// Page 1: the shelf from the front (x to the right, z up), dimensioned.
PlanPage front_page(const Shelf& s) {
    PlanPage pg;
    Box all{{1e300, 1e300, 0}, {-1e300, -1e300, -1e300}};
    auto grow = [&](const Box& b) {
        for (int k = 0; k < 3; ++k)
            all.min[k] = std::min(all.min[k], b.min[k]),
            all.max[k] = std::max(all.max[k], b.max[k]);
    };
    for (const Plank& p : s.planks) grow(plank_box(p, s.plank));
    for (const Item& it : s.items) grow(it.box);
    all.min.z = 0;
    const double left = kMargin + 25, top = kMargin + 12, w = pg.width - left - kMargin - 45,
                 h = pg.height - top - kMargin - 15;
    double scale = std::min(w / std::max(1.0, all.size().x), h / std::max(1.0, all.size().z));
    auto X = [&](double x) { return left + (x - all.min.x) * scale; };
    auto Y = [&](double z) { return top + h - (z - all.min.z) * scale; };
    text(pg, kMargin, kMargin + 4, "Front view (scale 1:" + fmt("%.0f", 1 / scale) + ", mm)", 5);
    line(pg, X(all.min.x) - 5, Y(0), X(all.max.x) + 5, Y(0));
    for (const Item& it : s.items) {
        rect(pg, X(it.box.min.x), Y(it.box.max.z), X(it.box.max.x), Y(it.box.min.z), 0.75, 0.85,
             1.0);
        text(pg, X(it.box.center().x), Y(it.box.center().z), it.name, 2.5, true);
    }
    for (const Plank& p : s.planks) {
        Box b = plank_box(p, s.plank);
        rect(pg, X(b.min.x), Y(b.max.z), X(b.max.x), Y(b.min.z), 0.80, 0.62, 0.40);
        text(pg, X(b.center().x), p.horizontal() ? Y(b.max.z) - 0.8 : Y(b.center().z),
             plank_label(p.id), 2.2, true);
    }
    dimension(pg, X(all.min.x), Y(0) + 8, X(all.max.x), Y(0) + 8, fmt("%.0f", all.size().x));
    dimension(pg, X(all.min.x) - 10, Y(0), X(all.min.x) - 10, Y(all.max.z), fmt("%.0f", all.max.z));
    // Height of each horizontal plank's top, on the right (one tick per distinct level).
    std::vector<double> levels;
    for (const Plank& p : s.planks)
        if (p.horizontal()) levels.push_back(plank_box(p, s.plank).max.z);
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end(),
                             [](double a, double b) { return std::abs(a - b) < 0.5; }),
                 levels.end());
    double xr = X(all.max.x) + 6, last_y = 1e300;
    for (double z : levels) {
        line(pg, xr, Y(z), xr + 3, Y(z));
        if (last_y - Y(z) < 3) continue;  // no room for the number; the tick stays
        text(pg, xr + 4, Y(z) + 1, fmt("%.0f", z), 2.5);
        last_y = Y(z);
    }
    text(pg, xr, top - 3, "plank tops", 2.5);
    return pg;
}

// Page(s) 2: each stock plank as a bar with its pieces in cutting order.
std::vector<PlanPage> cut_pages(const CutList& c, const Shelf& s) {
    std::vector<PlanPage> pages;
    const int per_page = 14;
    for (size_t b = 0; b < c.bars.size() || pages.empty(); ++b) {
        if (b % per_page == 0) {
            pages.emplace_back();
            std::string title = "Cut list: " + std::to_string(c.bars.size()) + " stock planks of " +
                                fmt("%.0f", c.stock.length) + " x " + fmt("%.0f", s.plank.width) +
                                " x " + fmt("%.0f", s.plank.thickness) + " mm, saw kerf " +
                                fmt("%.0f", c.stock.kerf) + " mm, waste " +
                                fmt("%.1f", c.waste_percent()) + " %";
            text(pages.back(), kMargin, kMargin + 4, title, 5);
        }
        if (b >= c.bars.size()) break;
        PlanPage& pg = pages.back();
        const double x0 = kMargin + 12, len = pg.width - x0 - kMargin,
                     y = kMargin + 14 + double(b % per_page) * 12.5, scale = len / c.stock.length;
        text(pg, kMargin, y + 5, std::to_string(b + 1), 3.5);
        Shape outline;
        outline.kind = Shape::Rect;
        outline.x0 = x0, outline.y0 = y, outline.x1 = x0 + len, outline.y1 = y + 7;
        pg.shapes.push_back(outline);
        for (size_t k = 0; k < c.bars[b].pieces.size(); ++k) {
            const CutPiece& piece = c.pieces[size_t(c.bars[b].pieces[k])];
            double a = x0 + c.offset(int(b), int(k)) * scale, e = a + piece.length * scale;
            rect(pg, a, y, e, y + 7, 0.80, 0.62, 0.40);
            std::string label = plank_label(piece.plank);
            label += ' ';
            label += fmt("%.0f", piece.length);
            text(pg, (a + e) / 2, y + 4.8, label, e - a > 18 ? 2.8 : 1.8, true);
        }
    }
    return pages;
}

// Page(s) 3: the hardware and the assembly order, as lines of text.
std::vector<PlanPage> build_pages(const Shelf& s) {
    std::vector<std::string> lines;
    Hardware h = shelf_hardware(s);
    auto count = [&](int n, const char* what) {
        std::string l = "  ";
        l += std::to_string(n);
        lines.push_back(l + what);
    };
    lines.push_back("Hardware to buy");
    count(h.screws_4x50, " wood screws 4 x 50 mm");
    count(h.dowels_8x40, " dowels 8 x 40 mm (and wood glue)");
    count(h.felt_pads, " felt pads under the planks on the floor");
    count(h.wall_anchors, " wall anchors (angle bracket, plug, screw)");
    lines.push_back("");
    lines.push_back("Assembly order (from the floor up; drill before screwing)");
    int n = 1;
    for (const AssemblyStep& st : assembly_order(s)) {
        std::string l = "  ";
        l += std::to_string(n++) + ". " + plank_label(st.plank) +
             (s.planks[size_t(st.plank)].horizontal() ? " (horizontal)" : " (vertical)");
        std::string onto;
        for (int q : st.onto)
            onto +=
                (onto.empty() ? "" : ", ") + (q < 0 ? std::string("the floor") : plank_label(q));
        l += onto.empty() ? ": lay it in place" : ": onto " + onto;
        std::string items = item_names(s, st.plank);
        if (!items.empty()) l += "; holds " + items;
        lines.push_back(l);
    }
    std::vector<PlanPage> pages;
    const size_t per_page = 36;
    for (size_t k = 0; k < lines.size(); ++k) {
        if (k % per_page == 0) pages.emplace_back();
        text(pages.back(), kMargin, kMargin + 5 + double(k % per_page) * 5, lines[k],
             k == 0 || lines[k].rfind("Assembly", 0) == 0 ? 4.5 : 3.5);
    }
    return pages;
}

std::string xml_escaped(const std::string& t) {
    std::string out;
    for (char ch : t) {
        if (ch == '&')
            out += "&amp;";
        else if (ch == '<')
            out += "&lt;";
        else if (ch == '>')
            out += "&gt;";
        else if (ch == '\'')
            out += "&apos;";
        else
            out += ch;
    }
    return out;
}

std::string pdf_escaped(const std::string& t) {
    std::string out;
    for (char ch : t) {
        if (ch == '(' || ch == ')' || ch == '\\') out += '\\';
        out += (unsigned char)ch < 128 ? ch : '?';
    }
    return out;
}

std::string page_stream(const PlanPage& pg) {
    const double k = 72 / 25.4;  // mm to points
    std::string out = "0.3 w\n";
    char buf[320];
    for (const Shape& s : pg.shapes) {
        double x0 = s.x0 * k, y0 = (pg.height - s.y0) * k, x1 = s.x1 * k,
               y1 = (pg.height - s.y1) * k;
        if (s.kind == Shape::Line) {
            std::snprintf(buf, sizeof buf, "%.2f %.2f m %.2f %.2f l S\n", x0, y0, x1, y1);
        } else if (s.kind == Shape::Rect) {
            std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f rg %.2f %.2f %.2f %.2f re %s\n", s.r,
                          s.g, s.b, std::min(x0, x1), std::min(y0, y1), std::abs(x1 - x0),
                          std::abs(y1 - y0), s.fill ? "B" : "S");
        } else {
            double size = s.size * k;
            // Helvetica's average advance is about half its size: enough to centre labels.
            double w = s.middle ? 0.5 * size * double(s.text.size()) : 0;
            std::snprintf(buf, sizeof buf, "0 0 0 rg BT /F1 %.2f Tf %.2f %.2f Td (", size,
                          x0 - w / 2, y0);
            out += buf;
            out += pdf_escaped(s.text) + ") Tj ET\n";
            continue;
        }
        out += buf;
    }
    return out;
}

}  // namespace

std::vector<PlanPage> shelf_plans(const Shelf& s, const CutList& cuts) {
    std::vector<PlanPage> pages = {front_page(s)};
    for (PlanPage& p : cut_pages(cuts, s)) pages.push_back(std::move(p));
    for (PlanPage& p : build_pages(s)) pages.push_back(std::move(p));
    return pages;
}

std::string page_svg(const PlanPage& pg) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%gmm\" height=\"%gmm\" "
                  "viewBox=\"0 0 %g %g\">\n<rect width=\"%g\" height=\"%g\" fill=\"white\"/>\n",
                  pg.width, pg.height, pg.width, pg.height, pg.width, pg.height);
    std::string out = buf;
    for (const Shape& s : pg.shapes) {
        if (s.kind == Shape::Line) {
            std::snprintf(buf, sizeof buf,
                          "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\" "
                          "stroke-width=\"0.1\"/>\n",
                          s.x0, s.y0, s.x1, s.y1);
        } else if (s.kind == Shape::Rect) {
            char col[8] = "none";
            if (s.fill)
                std::snprintf(col, sizeof col, "#%02x%02x%02x", int(s.r * 255 + 0.5),
                              int(s.g * 255 + 0.5), int(s.b * 255 + 0.5));
            std::snprintf(buf, sizeof buf,
                          "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
                          "fill=\"%s\" stroke=\"black\" stroke-width=\"0.1\"/>\n",
                          std::min(s.x0, s.x1), std::min(s.y0, s.y1), std::abs(s.x1 - s.x0),
                          std::abs(s.y1 - s.y0), col);
        } else {
            std::snprintf(
                buf, sizeof buf,
                "<text x=\"%.2f\" y=\"%.2f\" font-family=\"Helvetica, Arial, sans-serif\" "
                "font-size=\"%.2f\"%s>",
                s.x0, s.y0, s.size, s.middle ? " text-anchor=\"middle\"" : "");
            out += buf;
            out += xml_escaped(s.text) + "</text>\n";
            continue;
        }
        out += buf;
    }
    return out + "</svg>\n";
}

std::string plans_pdf(const std::vector<PlanPage>& pages) {
    std::vector<std::string> objects;  // 1 catalog, 2 pages, 3 font, then page and content pairs
    std::string kids;
    for (size_t k = 0; k < pages.size(); ++k) kids += std::to_string(4 + 2 * k) + " 0 R ";
    objects.push_back("<< /Type /Catalog /Pages 2 0 R >>");
    objects.push_back("<< /Type /Pages /Kids [" + kids + "] /Count " +
                      std::to_string(pages.size()) + " >>");
    objects.push_back("<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica >>");
    const double k = 72 / 25.4;
    for (size_t i = 0; i < pages.size(); ++i) {
        char box[96];
        std::snprintf(box, sizeof box, "[0 0 %.2f %.2f]", pages[i].width * k, pages[i].height * k);
        objects.push_back("<< /Type /Page /Parent 2 0 R /MediaBox " + std::string(box) +
                          " /Resources << /Font << /F1 3 0 R >> >> /Contents " +
                          std::to_string(5 + 2 * i) + " 0 R >>");
        std::string stream = page_stream(pages[i]);
        objects.push_back("<< /Length " + std::to_string(stream.size()) + " >>\nstream\n" + stream +
                          "endstream");
    }
    std::string out = "%PDF-1.4\n";
    std::vector<size_t> offsets;
    for (size_t i = 0; i < objects.size(); ++i) {
        offsets.push_back(out.size());
        out += std::to_string(i + 1) + " 0 obj\n" + objects[i] + "\nendobj\n";
    }
    size_t xref = out.size();
    out += "xref\n0 " + std::to_string(objects.size() + 1) + "\n0000000000 65535 f \n";
    char buf[32];
    for (size_t off : offsets) {
        std::snprintf(buf, sizeof buf, "%010zu 00000 n \n", off);
        out += buf;
    }
    out += "trailer\n<< /Size " + std::to_string(objects.size() + 1) +
           " /Root 1 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
    return out;
}

}  // namespace fab::shelf
