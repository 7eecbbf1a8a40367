#include "slicer/cleancolor/ooze_analysis.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/bitmap.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

bool is_auxiliary_type(const std::string& type) {
    std::string t;
    for (char c : type) t += char(std::tolower((unsigned char)c));
    if (t.empty()) return true;  // start code before any feature
    static const char* aux[] = {"skirt", "brim", "wipe tower", "prime-tower", "prime tower",
                                "rampart", "refill", "custom", "wipe"};
    for (const char* a : aux)
        if (t.find(a) != std::string::npos) return true;
    return false;
}

OozeReport analyze_ooze(const GcodeProgram& prog, const OozeParams& params) {
    OozeReport r;
    r.layers = prog.layers;
    r.filament_mm = prog.filament_mm;
    r.tool_changes = prog.tool_changes;
    std::vector<Vec2> off = params.offsets;
    int tools = int(std::max(prog.filament_mm.size(), off.size()));
    for (const GcodeSegment& s : prog.segments) tools = std::max(tools, s.tool + 1);
    off.resize(tools, Vec2{0, 0});
    r.filament_mm.resize(tools, 0.0);
    r.travel_by_tool.assign(tools, 0);
    r.print_by_tool.assign(tools, 0);
    r.travel_by_layer.assign(std::max(prog.layers, 1), 0);
    r.print_by_layer.assign(std::max(prog.layers, 1), 0);

    Bounds2 b;
    for (const GcodeSegment& s : prog.segments) {
        const double len = distance(s.from, s.to);
        if (s.feedrate > 0) r.move_time_s += len / s.feedrate;
        if (!s.extrude) r.travel_mm += len;
        if (s.extrude && !is_auxiliary_type(s.type)) {
            b.add(s.from + off[s.tool]);
            b.add(s.to + off[s.tool]);
        }
    }
    r.print_time_s = prog.footer_time_s >= 0 ? prog.footer_time_s : r.move_time_s;
    if (b.empty()) return r;
    const double res = params.resolution;
    const GridFrame f = GridFrame::covering(b, res, 8);
    std::vector<Bitmap> cur(tools, Bitmap(f, 0)), prev(tools, Bitmap(f, 0));
    int layer = 0;
    // Length of nozzle i's path a→b over another colour.
    auto over_other = [&](Vec2 a, Vec2 c, int i) {
        const double len = distance(a, c);
        const int steps = std::max(1, int(std::ceil(len / res)));
        const double step = len / steps;
        double sum = 0;
        for (int t = 0; t < steps; ++t) {
            Vec2 q = a + (c - a) * ((t + 0.5) / steps);
            int x = f.col(q.x), y = f.row(q.y);
            if (!f.inside(x, y)) continue;
            for (int o = 0; o < tools; ++o)
                if (o != i && (cur[o].at(x, y) || prev[o].at(x, y))) {
                    sum += step;
                    break;
                }
        }
        return sum;
    };
    for (const GcodeSegment& s : prog.segments) {
        if (s.layer != layer) {
            for (int t = 0; t < tools; ++t) {
                std::swap(prev[t], cur[t]);
                std::fill(cur[t].data.begin(), cur[t].data.end(), 0);
            }
            layer = s.layer;
        }
        const int L = std::min(s.layer, int(r.travel_by_layer.size()) - 1);
        for (int i = 0; i < tools; ++i) {
            if (s.extrude && i == s.tool) continue;
            double d = over_other(s.from + off[i], s.to + off[i], i);
            if (d == 0) continue;
            if (s.extrude) r.print_by_tool[i] += d, r.print_by_layer[L] += d, r.ooze_print_mm += d;
            else r.travel_by_tool[i] += d, r.travel_by_layer[L] += d, r.ooze_travel_mm += d;
        }
        if (s.extrude && !is_auxiliary_type(s.type)) {
            double w = s.width > 0 ? s.width : params.default_width;
            stamp_segment(cur[s.tool], s.from + off[s.tool], s.to + off[s.tool], w);
        }
    }
    return r;
}

}  // namespace fab::cleancolor
