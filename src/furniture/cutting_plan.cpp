#include "furniture/cutting_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace fab::furniture {

std::vector<PlacedPart> place_parts(const std::vector<std::string>& names,
                                    const std::vector<Paths>& outlines,
                                    const std::vector<PartRasters>& rasters, const Layout& l,
                                    double pixel) {
    std::vector<PlacedPart> out;
    for (size_t i = 0; i < outlines.size(); ++i) {
        const Placement& p = l.parts[i];
        const RasterPart& r = rasters[i].orientations[p.orientation];
        PlacedPart pp;
        pp.name = names[i];
        pp.board = p.board;
        Paths rotated = outlines[i];
        int q = int(std::lround(r.rotation_deg / 90.0)) & 3;
        if (std::fmod(r.rotation_deg, 90.0) == 0) {
            for (Path& ring : rotated)
                for (Vec2& v : ring) {
                    Vec2 w = v;
                    for (int k = 0; k < q; ++k) w = {-w.y, w.x};
                    v = w;
                }
        } else {
            rotated = rotate(outlines[i], deg2rad(r.rotation_deg));
        }
        pp.outline = translate(rotated, placement_translation(r, pixel, p.x, p.y));
        out.push_back(std::move(pp));
    }
    return out;
}

Paths cut_paths(const Paths& outline, double kerf) {
    if (kerf <= 0) return outline;
    return offset(outline, kerf / 2, JoinType::Round, 3.0, 0.001);
}

namespace {

// The boards side by side, `gap` apart: each one's x, and the width and height of them all.
struct BoardRow {
    std::vector<double> x;
    double width = 0, height = 0;
};
BoardRow board_row(const std::vector<BoardMm>& boards, double gap) {
    BoardRow row;
    double acc = 0;
    for (const BoardMm& b : boards) {
        row.x.push_back(acc);
        row.width = acc + b.w, row.height = std::max(row.height, b.h);
        acc += b.w + gap;
    }
    return row;
}

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
    return buf;
}

std::string xml_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else if (c == '"')
            o += "&quot;";
        else
            o += c;
    }
    return o;
}

}  // namespace

std::string cutting_svg(const std::vector<PlacedPart>& parts, const std::vector<BoardMm>& boards,
                        const PlanOptions& o) {
    const BoardRow row = board_row(boards, o.gap);
    const std::vector<double>& ox = row.x;
    const double W = row.width, H = row.height;
    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(W) << "mm\" height=\""
      << fmt(H) << "mm\" viewBox=\"0 0 " << fmt(W) << " " << fmt(H) << "\">\n";
    // y flipped so the board's origin is at the bottom-left, as in the DXF.
    for (size_t b = 0; b < boards.size(); ++b)
        s << "<rect x=\"" << fmt(ox[b]) << "\" y=\"" << fmt(H - boards[b].h) << "\" width=\""
          << fmt(boards[b].w) << "\" height=\"" << fmt(boards[b].h)
          << "\" style=\"fill:none;stroke:#000000;stroke-width:0.5\"/>\n";
    for (const PlacedPart& p : parts) {
        double dx = ox[p.board];
        s << "<path id=\"" << xml_escape(p.name)
          << "\" style=\"fill:none;stroke:#FF0000;stroke-width:0.2\" d=\"";
        for (const Path& ring : cut_paths(p.outline, o.kerf)) {
            for (size_t k = 0; k < ring.size(); ++k)
                s << (k ? "L" : "M") << fmt(ring[k].x + dx) << " " << fmt(H - ring[k].y) << " ";
            s << "Z ";
        }
        s << "\"/>\n";
        for (const Path& m : p.marks) {
            s << "<path style=\"fill:none;stroke:#0000FF;stroke-width:0.2\" d=\"";
            for (size_t k = 0; k < m.size(); ++k)
                s << (k ? "L" : "M") << fmt(m[k].x + dx) << " " << fmt(H - m[k].y) << " ";
            s << "Z\"/>\n";
        }
        Bounds2 bb = bounds(p.outline);
        double size = std::clamp(std::min(bb.size().x, bb.size().y) / 6, 3.0, 40.0);
        s << "<text x=\"" << fmt(bb.center().x + dx) << "\" y=\"" << fmt(H - bb.center().y)
          << "\" font-size=\"" << fmt(size) << "\" text-anchor=\"middle\" style=\"fill:#000000\">"
          << xml_escape(p.name) << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

namespace {

void group(std::ostringstream& s, int code, const std::string& value) {
    s << code << "\n" << value << "\n";
}

void polyline(std::ostringstream& s, const Path& ring, double dx, const char* layer) {
    group(s, 0, "POLYLINE");
    group(s, 8, layer);
    group(s, 66, "1");
    group(s, 10, "0.0");
    group(s, 20, "0.0");
    group(s, 30, "0.0");
    group(s, 70, "1");
    for (Vec2 v : ring) {
        group(s, 0, "VERTEX");
        group(s, 8, layer);
        group(s, 10, fmt(v.x + dx));
        group(s, 20, fmt(v.y));
        group(s, 30, "0.0");
    }
    group(s, 0, "SEQEND");
    group(s, 8, layer);
}

}  // namespace

std::string cutting_dxf(const std::vector<PlacedPart>& parts, const std::vector<BoardMm>& boards,
                        const PlanOptions& o) {
    const BoardRow row = board_row(boards, o.gap);
    const std::vector<double>& ox = row.x;
    const double W = row.width, H = row.height;
    std::ostringstream s;
    group(s, 999, "fabsynth furniture cutting plan (mm)");
    group(s, 0, "SECTION");
    group(s, 2, "HEADER");
    group(s, 9, "$ACADVER");
    group(s, 1, "AC1009");
    group(s, 9, "$INSUNITS");
    group(s, 70, "4");
    group(s, 9, "$EXTMIN");
    group(s, 10, "0.0");
    group(s, 20, "0.0");
    group(s, 30, "0.0");
    group(s, 9, "$EXTMAX");
    group(s, 10, fmt(W));
    group(s, 20, fmt(H));
    group(s, 30, "0.0");
    group(s, 0, "ENDSEC");
    group(s, 0, "SECTION");
    group(s, 2, "TABLES");
    group(s, 0, "TABLE");
    group(s, 2, "LTYPE");
    group(s, 70, "1");
    group(s, 0, "LTYPE");
    group(s, 2, "CONTINUOUS");
    group(s, 70, "0");
    group(s, 3, "Solid line");
    group(s, 72, "65");
    group(s, 73, "0");
    group(s, 40, "0.0");
    group(s, 0, "ENDTAB");
    group(s, 0, "TABLE");
    group(s, 2, "LAYER");
    const char* layers[][2] = {
        {"0", "7"}, {"CUT", "1"}, {"DRILL", "5"}, {"LABELS", "7"}, {"BOARD", "8"}};
    group(s, 70, std::to_string(std::size(layers)));
    for (auto& l : layers) {
        group(s, 0, "LAYER");
        group(s, 2, l[0]);
        group(s, 70, "0");
        group(s, 62, l[1]);
        group(s, 6, "CONTINUOUS");
    }
    group(s, 0, "ENDTAB");
    group(s, 0, "TABLE");
    group(s, 2, "STYLE");
    group(s, 70, "1");
    group(s, 0, "STYLE");
    group(s, 2, "STANDARD");
    group(s, 70, "0");
    group(s, 40, "0.0");
    group(s, 41, "1.0");
    group(s, 50, "0.0");
    group(s, 71, "0");
    group(s, 42, "2.5");
    group(s, 3, "txt");
    group(s, 4, "");
    group(s, 0, "ENDTAB");
    group(s, 0, "ENDSEC");
    group(s, 0, "SECTION");
    group(s, 2, "ENTITIES");
    for (size_t b = 0; b < boards.size(); ++b)
        polyline(s, rectangle({0, 0}, {boards[b].w, boards[b].h}), ox[b], "BOARD");
    for (const PlacedPart& p : parts) {
        double dx = ox[p.board];
        for (const Path& ring : cut_paths(p.outline, o.kerf)) polyline(s, ring, dx, "CUT");
        for (const Path& m : p.marks) polyline(s, m, dx, "DRILL");
        Bounds2 bb = bounds(p.outline);
        double size = std::clamp(std::min(bb.size().x, bb.size().y) / 6, 3.0, 40.0);
        group(s, 0, "TEXT");
        group(s, 8, "LABELS");
        group(s, 10, fmt(bb.center().x + dx));
        group(s, 20, fmt(bb.center().y));
        group(s, 30, "0.0");
        group(s, 40, fmt(size));
        std::string label;
        for (char c : p.name) label += (c >= 32 && c < 127) ? c : '_';
        group(s, 1, label);
    }
    group(s, 0, "ENDSEC");
    group(s, 0, "EOF");
    return s.str();
}

std::vector<DxfPolyline> read_dxf_polylines(const std::string& text) {
    std::vector<DxfPolyline> out;
    std::istringstream in(text);
    std::vector<std::pair<int, std::string>> g;
    std::string code, value;
    while (std::getline(in, code) && std::getline(in, value)) {
        auto trim = [](std::string& v) {
            while (!v.empty() && (v.back() == '\r' || v.back() == ' ')) v.pop_back();
            while (!v.empty() && v.front() == ' ') v.erase(v.begin());
        };
        trim(code), trim(value);
        g.push_back({std::stoi(code), value});
    }
    for (size_t k = 0; k < g.size(); ++k) {
        if (g[k].first != 0 || g[k].second != "POLYLINE") continue;
        DxfPolyline pl;
        size_t j = k + 1;
        for (; j < g.size() && g[j].first != 0; ++j) {
            if (g[j].first == 8) pl.layer = g[j].second;
            if (g[j].first == 70) pl.closed = (std::stoi(g[j].second) & 1) != 0;
        }
        while (j < g.size() && g[j].first == 0 && g[j].second == "VERTEX") {
            Vec2 v;
            size_t i = j + 1;
            for (; i < g.size() && g[i].first != 0; ++i) {
                if (g[i].first == 10) v.x = std::stod(g[i].second);
                if (g[i].first == 20) v.y = std::stod(g[i].second);
            }
            pl.points.push_back(v);
            j = i;
        }
        out.push_back(pl);
        k = j;
    }
    return out;
}

}  // namespace fab::furniture
