#include "slicer/perimeters.h"

#include <algorithm>

namespace fab::slicer {

namespace {
constexpr double kInsetOverlapTolerance = 0.4;  // PrusaSlicer INSET_OVERLAP_TOLERANCE
constexpr double kTiny = 1e-6;

// Offset inwards by `distance` removing parts narrower than `min_spacing`.
Paths inset(const Paths& p, double distance, double min_spacing) {
    return offset(offset(p, -(distance + min_spacing / 2 - kTiny)), min_spacing / 2 - kTiny);
}

// A centre line of a thin strip: the strip shrunk until it nearly vanishes, then its longest
// ring opened into a polyline. Good for straight thin walls; curved ones get several pieces.
std::vector<Path> thin_centrelines(const Paths& thin, double width) {
    std::vector<Path> out;
    for (const PolygonWithHoles& part : to_polygons(thin)) {
        Paths one = to_paths({part});
        double a = area(one);
        double len = perimeter(part.outer) / 2;
        if (len < width || a < width * width * 0.5) continue;
        double thickness = a / len;
        if (thickness < width * 0.3) continue;
        Paths core = offset(one, -thickness / 2 + 0.01);
        for (const Path& ring : core) {
            if (!is_ccw(ring) || ring.size() < 2) continue;
            // the two long sides of the shrunk strip run along the centre line: keep half
            Path line;
            size_t far = 0;
            double best = -1;
            for (size_t k = 0; k < ring.size(); ++k) {
                double d = distance(ring[0], ring[k]);
                if (d > best) best = d, far = k;
            }
            for (size_t k = 0; k <= far; ++k) line.push_back(ring[k]);
            if (perimeter(line) - distance(line.front(), line.back()) < 0 || line.size() < 2) continue;
            if (distance(line.front(), line.back()) >= width) out.push_back(std::move(line));
        }
    }
    return out;
}
}  // namespace

PerimeterResult make_perimeters(const Paths& slices, const PerimeterParams& p) {
    PerimeterResult out;
    const double we = p.external.width, se = p.external.spacing();
    const double sp = p.perimeter.spacing();
    Paths last = slices;
    int done = 0;
    for (int i = 0; i < p.count; ++i) {
        Paths loops;
        if (i == 0) {
            double min_spacing = se * (1 - kInsetOverlapTolerance);
            loops = p.thin_walls ? inset(last, we / 2, min_spacing) : offset(last, -we / 2);
            if (p.thin_walls) {
                Paths covered = offset(loops, we / 2 + min_spacing / 2);
                Paths thin = difference(last, covered);
                thin = offset(offset(thin, -we * 0.25), we * 0.25);  // ignore slivers
                for (Path& line : thin_centrelines(thin, we)) {
                    ExtrusionPath e;
                    e.polyline = std::move(line);
                    e.role = Role::ExternalPerimeter;
                    e.extruder = p.extruder;
                    e.width = we;
                    e.height = p.external.height;
                    out.thin_walls.push_back(std::move(e));
                }
            }
        } else {
            double distance = i == 1 ? 0.5 * (se + sp) : sp;
            loops = inset(last, distance, sp * (1 - kInsetOverlapTolerance));
        }
        if (loops.empty()) break;
        Paths region = loops;
        const Flow& f = i == 0 ? p.external : p.perimeter;
        for (Path& ring : loops) {
            if (ring.size() < 3) continue;
            ExtrusionPath e;
            e.polyline = std::move(ring);
            e.role = i == 0 ? Role::ExternalPerimeter : Role::Perimeter;
            e.extruder = p.extruder;
            e.width = f.width;
            e.height = f.height;
            e.closed = true;
            e.depth = i;
            out.loops.push_back(std::move(e));
        }
        last = std::move(region);  // the region bounded by this loop's centre line
        ++done;
    }
    if (done == 0 && p.count > 0) return out;  // nothing wide enough: no infill either
    double ins = done == 0 ? 0 : (done == 1 ? se / 2 : sp / 2);
    if (ins > 0) ins -= p.infill_overlap.of(ins + p.solid_spacing / 2);
    double min_fill = p.solid_spacing * (1 - kInsetOverlapTolerance);
    Paths base = done == 0 ? slices : last;
    out.infill_area = offset(offset(base, -ins - min_fill / 2), min_fill / 2);
    return out;
}

}  // namespace fab::slicer
