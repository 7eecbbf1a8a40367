#include "slicer/gcode_reader.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <cmath>
#include <map>

namespace fab::slicer {

namespace {

bool field(std::string_view line, char letter, double& out) {
    for (size_t k = 0; k < line.size(); ++k) {
        if (line[k] == ';') return false;
        if ((line[k] == letter) && (k == 0 || line[k - 1] == ' ')) {
            const char* b = line.data() + k + 1;
            const char* e = line.data() + line.size();
            const char* semi = static_cast<const char*>(std::memchr(b, ';', size_t(e - b)));
            if (semi) e = semi;
            // from_chars does not accept a leading '+' nor ".5"-style values on all libs: patch
            std::string tmp(b, size_t(std::find(b, e, ' ') - b));
            if (tmp.empty()) return false;
            if (tmp[0] == '.') tmp.insert(0, "0");
            if (tmp.rfind("-.", 0) == 0) tmp.insert(1, "0");
            auto r = std::from_chars(tmp.data(), tmp.data() + tmp.size(), out);
            return r.ec == std::errc();
        }
    }
    return false;
}

}  // namespace

GcodeInfo read_gcode(const std::string& text) {
    GcodeInfo g;
    Vec2 pos;
    double z = 0, e = 0, last_layer_z = -1e9;
    bool relative_e = false, pos_known = false, in_loop = false;
    int tool = 0;
    std::string type;
    std::map<long, size_t> by_z;  // z in 1/100 mm -> layer
    auto layer_at = [&](double zz) -> GcodeLayer& {
        long key = std::lround(zz * 100);
        auto it = by_z.find(key);
        if (it == by_z.end()) {
            it = by_z.emplace(key, g.layers.size()).first;
            g.layers.push_back({});
            g.layers.back().z = double(key) / 100;
        }
        return g.layers[it->second];
    };
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string_view line(text.data() + start, end - start);
        start = end + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.empty()) continue;
        if (line[0] == ';') {
            if (line.rfind(";TYPE:", 0) == 0) {
                type = std::string(line.substr(6));
                in_loop = false;
            }
            continue;
        }
        if (line[0] == 'T' && line.size() > 1 && std::isdigit((unsigned char)line[1])) {
            tool = std::atoi(std::string(line.substr(1)).c_str());
            if (size_t(tool) >= g.filament_mm.size()) g.filament_mm.resize(size_t(tool) + 1, 0);
            in_loop = false;
            continue;
        }
        if (line.rfind("M83", 0) == 0) relative_e = true;
        if (line.rfind("M82", 0) == 0) relative_e = false;
        if (line.rfind("G92", 0) == 0) {
            double v;
            if (field(line, 'E', v)) e = v;
            continue;
        }
        if (line.rfind("G28", 0) == 0) {
            pos_known = false;
            continue;
        }
        bool g1 = line.rfind("G1 ", 0) == 0 || line.rfind("G0 ", 0) == 0 || line == "G1";
        if (!g1) continue;
        ++g.moves;
        double x = pos.x, y = pos.y, nz = z, ne = e, v;
        bool has_xy = false;
        if (field(line, 'X', v)) x = v, has_xy = true;
        if (field(line, 'Y', v)) y = v, has_xy = true;
        if (field(line, 'Z', v)) nz = v;
        double de = 0;
        if (field(line, 'E', v)) {
            de = relative_e ? v : v - e;
            ne = relative_e ? e + v : v;
        }
        if (size_t(tool) >= g.filament_mm.size()) g.filament_mm.resize(size_t(tool) + 1, 0);
        g.filament_mm[size_t(tool)] += de;
        Vec2 np{x, y};
        if (has_xy) {
            bool had = pos_known;
            double tmp;
            if (field(line, 'X', tmp) && field(line, 'Y', tmp)) pos_known = true;
            if (pos_known) g.xy.add(np);
            if (de > 1e-9 && had && distance(np, pos) > 0) {
                if (nz < last_layer_z - 1e-6) g.z_increasing = false;
                last_layer_z = std::max(last_layer_z, nz);
                GcodeLayer& L = layer_at(nz);
                L.extrusions.push_back({pos, np, de, tool, type});
                if (type == "External perimeter") {
                    if (!in_loop || L.external_loops.empty() ||
                        distance(L.external_loops.back().back(), pos) > 1e-6)
                        L.external_loops.push_back({pos});
                    L.external_loops.back().push_back(np);
                    in_loop = true;
                }
            } else if (de <= 1e-9) {
                in_loop = false;
            }
        }
        pos = np;
        z = nz;
        e = ne;
    }
    std::sort(g.layers.begin(), g.layers.end(), [](const GcodeLayer& a, const GcodeLayer& b) { return a.z < b.z; });
    return g;
}

Bitmap external_region(const GcodeLayer& layer, const GridFrame& frame) {
    Paths loops;
    for (const Path& p : layer.external_loops)
        if (p.size() >= 3) loops.push_back(p);
    return rasterize(loops, frame, FillRule::EvenOdd);
}

std::vector<LayerIoU> compare_external_regions(const GcodeInfo& a, const GcodeInfo& b, double pixel) {
    std::map<long, std::pair<const GcodeLayer*, const GcodeLayer*>> pairs;
    for (const GcodeLayer& l : a.layers)
        if (!l.external_loops.empty()) pairs[std::lround(l.z * 100)].first = &l;
    for (const GcodeLayer& l : b.layers)
        if (!l.external_loops.empty()) pairs[std::lround(l.z * 100)].second = &l;
    std::vector<std::pair<long, std::pair<const GcodeLayer*, const GcodeLayer*>>> list(pairs.begin(), pairs.end());
    std::vector<LayerIoU> out(list.size());
    tbb::parallel_for(size_t(0), list.size(), [&](size_t k) {
        auto [la, lb] = list[k].second;
        out[k].z = double(list[k].first) / 100;
        if (!la || !lb) return;
        Bounds2 bb;
        for (const GcodeLayer* l : {la, lb})
            for (const Path& p : l->external_loops)
                for (const Vec2& q : p) bb.add(q);
        GridFrame f = GridFrame::covering(bb, pixel, 2);
        Bitmap ra = external_region(*la, f), rb = external_region(*lb, f);
        long inter = 0, uni = 0;
        for (size_t i = 0; i < ra.data.size(); ++i) {
            inter += ra.data[i] && rb.data[i];
            uni += ra.data[i] || rb.data[i];
        }
        out[k].iou = uni ? double(inter) / double(uni) : 1.0;
    });
    return out;
}

}  // namespace fab::slicer
