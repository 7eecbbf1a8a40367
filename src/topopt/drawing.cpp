// Pictures and drawings of a result: density PNG, outline SVG (mm) and DXF R12 (mm).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "topopt/topopt.h"

namespace fab::topopt {

Image density_image(const Problem& p, const std::vector<double>& densities, int scale) {
    scale = std::max(1, scale);
    Image img(p.nelx * scale, p.nely * scale);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            int i = x / scale, j = p.nely - 1 - y / scale;  // picture row 0 is the top
            double rho = std::clamp(densities[p.element(i, j)], 0.0, 1.0);
            auto v = std::uint8_t(std::lround(255.0 * (1.0 - rho)));
            img.at(x, y) = {v, v, v};
        }
    return img;
}

namespace {

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", v);
    std::string s = buf;
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s == "-0" ? "0" : s;
}

}  // namespace

std::string outline_svg(const Problem& p, const Paths& rings) {
    const double w = p.nelx * p.h, hgt = p.nely * p.h;
    std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt(w) + "mm\" height=\"" +
         fmt(hgt) + "mm\" viewBox=\"0 0 " + fmt(w) + " " + fmt(hgt) + "\">\n";
    s += "<title>fabsynth topopt outline</title>\n";
    s += "<path fill=\"none\" stroke=\"#FF0000\" stroke-width=\"0.1\" d=\"";
    for (const Path& ring : rings) {
        for (size_t k = 0; k < ring.size(); ++k) {
            s += k == 0 ? "M" : " L";
            s += fmt(ring[k].x - p.origin.x) + " " + fmt(hgt - (ring[k].y - p.origin.y));
        }
        if (!ring.empty()) s += " Z ";
    }
    s += "\"/>\n</svg>\n";
    return s;
}

std::string outline_dxf(const Problem& p, const Paths& rings) {
    std::string s;
    auto pair = [&s](int code, const std::string& value) {
        s += std::to_string(code) + "\n" + value + "\n";
    };
    const double x0 = p.origin.x, y0 = p.origin.y, x1 = x0 + p.nelx * p.h, y1 = y0 + p.nely * p.h;
    pair(0, "SECTION");
    pair(2, "HEADER");
    pair(9, "$ACADVER");
    pair(1, "AC1009");
    pair(9, "$INSUNITS");
    pair(70, "4");
    pair(9, "$EXTMIN");
    pair(10, fmt(x0));
    pair(20, fmt(y0));
    pair(9, "$EXTMAX");
    pair(10, fmt(x1));
    pair(20, fmt(y1));
    pair(0, "ENDSEC");
    pair(0, "SECTION");
    pair(2, "TABLES");
    pair(0, "TABLE");
    pair(2, "LTYPE");
    pair(70, "1");
    pair(0, "LTYPE");
    pair(2, "CONTINUOUS");
    pair(70, "0");
    pair(3, "Solid line");
    pair(72, "65");
    pair(73, "0");
    pair(40, "0.0");
    pair(0, "ENDTAB");
    pair(0, "TABLE");
    pair(2, "LAYER");
    pair(70, "2");
    // Holes are cut before outers (laser habit), so they get their own layer.
    for (auto [name, colour] : {std::pair{"cut_inner", "5"}, std::pair{"cut_outer", "1"}}) {
        pair(0, "LAYER");
        pair(2, name);
        pair(70, "0");
        pair(62, colour);
        pair(6, "CONTINUOUS");
    }
    pair(0, "ENDTAB");
    pair(0, "ENDSEC");
    pair(0, "SECTION");
    pair(2, "ENTITIES");
    for (const Path& ring : rings) {
        if (ring.size() < 3) continue;
        const char* layer = signed_area(ring) >= 0 ? "cut_outer" : "cut_inner";
        pair(0, "POLYLINE");
        pair(8, layer);
        pair(66, "1");
        pair(10, "0.0");
        pair(20, "0.0");
        pair(30, "0.0");
        pair(70, "1");  // closed
        for (Vec2 v : ring) {
            pair(0, "VERTEX");
            pair(8, layer);
            pair(10, fmt(v.x));
            pair(20, fmt(v.y));
            pair(30, "0.0");
        }
        pair(0, "SEQEND");
        pair(8, layer);
    }
    pair(0, "ENDSEC");
    pair(0, "EOF");
    return s;
}

}  // namespace fab::topopt
