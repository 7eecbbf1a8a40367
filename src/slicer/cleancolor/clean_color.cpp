// The Clean Color chain (thesis 1.1, Fig. 1.2/1.3): azimuth -> slicing -> rampart -> ordering
// -> navigation (+ seams, AO) -> refill -> G-code -> ooze metrics.
#include "slicer/cleancolor/clean_color.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/progress.h"
#include "slicer/cleancolor/travel_planner.h"
#include "slicer/flow.h"
#include "slicer/gcode_writer.h"

namespace fab::cleancolor {

CleanColorParams CleanColorParams::all_on() {
    CleanColorParams p;
    p.azimuth = p.rampart = p.ordering = p.planner = p.refill = true;
    return p;
}

std::vector<ColorLayer> color_layers(const std::vector<slicer::Layer>& layers, int extruders) {
    std::vector<ColorLayer> out(layers.size());
    for (size_t l = 0; l < layers.size(); ++l) {
        out[l].z = layers[l].z;
        out[l].height = layers[l].height;
        out[l].regions.resize(std::max(1, extruders));
        for (const slicer::LayerRegion& r : layers[l].regions)
            if (r.extruder >= 0 && r.extruder < int(out[l].regions.size()))
                out[l].regions[r.extruder].insert(out[l].regions[r.extruder].end(),
                                                  r.slices.begin(), r.slices.end());
    }
    return out;
}

std::vector<Vec2> extruder_offsets(const slicer::PrintSettings& s, int extruders) {
    std::vector<Vec2> off;
    for (int e = 0; e < std::max(1, extruders); ++e)
        off.push_back(slicer::per_extruder(s.extruder_offset, e));
    Vec2 o0 = off[0];
    for (Vec2& v : off) v -= o0;
    return off;
}

namespace {

Role planner_role(const slicer::ExtrusionPath& e) {
    using R = slicer::Role;
    switch (e.role) {
        case R::ExternalPerimeter:
            return Role::ExternalPerimeter;
        case R::Perimeter:
            return Role::Perimeter;
        case R::InternalInfill:
            return Role::Infill;
        case R::SolidInfill:
        case R::TopSolidInfill:
        case R::BridgeInfill:
        case R::GapFill:
            return Role::SolidInfill;
        case R::SkirtBrim:
        case R::Rampart:
            return Role::Rampart;  // wiping structures: printed first, fixed start
        case R::Refill:
            return Role::Refill;
        default:
            return Role::Other;
    }
}

Stroke to_stroke(const slicer::ExtrusionPath& e) {
    Stroke st;
    st.points = e.polyline;
    st.closed = e.closed;
    st.extruder = e.extruder;
    st.role = planner_role(e);
    st.width = e.width;
    return st;
}

}  // namespace

int colours_used(const Model& model) {
    std::set<int> used;
    for (const Volume& v : model.volumes) used.insert(v.extruder);
    return int(used.size());
}

namespace {

int extruders_used(const Model& m) {
    int n = 1;
    for (const Volume& v : m.volumes) n = std::max(n, v.extruder);
    return n;
}

// The free channel between the rampart walls, for refill detection.
Bitmap channel_mask(const Rampart& r, double width, double res) {
    Paths free_space = difference(offset(r.outer_wall, -width), offset(r.inner_wall, width));
    Bounds2 b = bounds(r.outer_wall);
    if (b.empty()) return Bitmap{};
    return rasterize(free_space, GridFrame::covering(b, res, 2));
}

// Bead width giving `filament` mm of filament over `length` mm at layer height h.
double refill_width(double filament, double length, double h, const slicer::PrintSettings& s,
                    int e) {
    double mm3_per_mm = filament / slicer::filament_per_mm3(s, e) / std::max(length, 1e-6);
    return std::max(0.05, (mm3_per_mm - kPi / 4 * h * h) / h + h);
}

// A thread's buffers, reused from one layer to the next.
struct LayerScratch {
    NavigationScratch nav;
    InclusionScratch inclusion;
};

void plan_layer(slicer::Layer& layer, int index, const std::vector<Stroke>& rampart_walls,
                const Rampart* ramp, const Bitmap* mask, const std::vector<Vec2>& off,
                const std::vector<Paths>& regions, const std::vector<Paths>* below,
                const std::vector<Stroke>* strokes_below, const CleanColorParams& p,
                const slicer::PrintSettings& s, const VisibilityGrid* ao, PlannerStats& stats,
                LayerScratch& scratch) {
    // Strokes: wiping structures first (rampart, skirt), then the part in inclusion order.
    std::vector<slicer::ExtrusionPath> src;
    std::vector<Stroke> fixed, rest;
    std::vector<int> fixed_src, rest_src;
    for (const Stroke& w : rampart_walls) {
        slicer::ExtrusionPath e;
        e.polyline = w.points;
        e.closed = true;
        e.role = slicer::Role::Rampart;
        e.extruder = w.extruder;
        e.width = w.width;
        e.height = layer.height;
        e.speed = p.rampart_params.speed;
        fixed_src.push_back(int(src.size()));
        src.push_back(e);
        fixed.push_back(w);
    }
    for (const slicer::ExtrusionPath& e : layer.paths) {
        if (e.polyline.empty() || e.travel) continue;
        const Stroke st = to_stroke(e);
        (st.role == Role::Rampart ? fixed_src : rest_src).push_back(int(src.size()));
        (st.role == Role::Rampart ? fixed : rest).push_back(st);
        src.push_back(e);
    }
    std::vector<int> order(rest.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = int(k);
    InclusionTree tree;
    if (p.ordering) {
        tree = inclusion_tree(rest, p.inclusion, &scratch.inclusion);
        order = tree.order;
    }
    const bool free_order = p.ordering && p.order_mode != OrderMode::Tree && p.planner;
    if (p.grouped() && !order.empty()) {
        // One colour after the other (each in inclusion order), starting with the extruder
        // that printed last (the outer rampart wall, or alternating without a rampart).
        const int ne = int(off.size());
        const int first = rampart_walls.empty() ? index % ne : rampart_walls.back().extruder;
        std::vector<int> grouped;
        for (int g = 0; g < ne; ++g)
            for (int k : order)
                if (rest[k].extruder == (first + g) % ne) grouped.push_back(k);
        for (int k : order)
            if (rest[k].extruder < 0 || rest[k].extruder >= ne) grouped.push_back(k);
        order = grouped;
    }
    NavigationInput in;
    in.offsets = off;
    in.regions = regions;
    if (below) in.regions_below = *below;
    if (strokes_below) in.strokes_below = *strokes_below;
    std::vector<int> stroke_src;
    for (size_t k = 0; k < fixed.size(); ++k)
        in.strokes.push_back(fixed[k]), stroke_src.push_back(fixed_src[k]);
    for (int k : order) in.strokes.push_back(rest[k]), stroke_src.push_back(rest_src[k]);
    FreeOrder fo;
    if (free_order) {
        // Each path must precede its nearest enclosing path (zone -> path above it).
        fo.fixed = int(fixed.size());
        fo.group = p.grouped();
        fo.both = p.order_mode == OrderMode::Best;
        std::vector<int> at(rest.size(), -1);  // rest index -> in.strokes index
        for (size_t q = 0; q < order.size(); ++q) at[order[q]] = fo.fixed + int(q);
        fo.parent.assign(in.strokes.size(), -1);
        for (const InclusionNode& nd : tree.nodes) {
            if (nd.zone || nd.stroke < 0 || nd.parent < 0) continue;
            const int up = tree.nodes[nd.parent].parent;
            if (up >= 0 && !tree.nodes[up].zone)
                fo.parent[at[nd.stroke]] = at[tree.nodes[up].stroke];
        }
    }
    std::vector<slicer::ExtrusionPath> out;
    if (!p.planner) {
        for (int k : stroke_src) out.push_back(src[k]);
        layer.paths = std::move(out);
        return;
    }
    if (ramp) in.channel = ramp->channel;
    const double z = layer.slice_z();
    if (ao) in.ao = [ao, z](Vec2 q) { return double(ao->at({q.x, q.y, z})); };
    PlannerParams pp;
    pp.nav = p.nav;
    pp.entry_slack_mm = p.entry_slack_mm;
    pp.refill = p.refill && ramp;
    pp.refill_params = p.refill_params;
    pp.refill_params.layer_height = layer.height;
    pp.layer_index = index;
    Vec2 start = in.strokes.empty()
                     ? Vec2{}
                     : in.strokes.front().points.front() -
                           off[std::clamp(in.strokes.front().extruder, 0, int(off.size()) - 1)];
    // Every layer starts at the first rampart wall's start (the same on all layers) and ends
    // there, so layers are planned independently.
    std::vector<Move> moves;
    if (!rampart_walls.empty()) {
        const Stroke& w0 = rampart_walls.front();
        const int e0 = std::clamp(w0.extruder, 0, int(off.size()) - 1);
        Vec2 finish = w0.points.front() - off[e0];
        moves = plan_travel(in, finish, pp, mask, &stats, &finish, e0, &scratch.nav,
                            free_order ? &fo : nullptr);
    } else {
        moves = plan_travel(in, start, pp, mask, &stats, nullptr, 0, &scratch.nav,
                            free_order ? &fo : nullptr);
    }
    for (const Move& m : moves) {
        slicer::ExtrusionPath e;
        e.extruder = m.extruder;
        e.height = layer.height;
        if (m.travel) {
            e.travel = true;
            for (Vec2 q : m.points)
                e.polyline.push_back(q + off[std::clamp(m.extruder, 0, int(off.size()) - 1)]);
            if (e.polyline.size() < 2) continue;
        } else if (m.role == Role::Refill) {
            e.role = slicer::Role::Refill;
            e.polyline = m.points;
            e.speed = m.speed;
            double len = 0;
            for (size_t k = 1; k < m.points.size(); ++k)
                len += distance(m.points[k - 1], m.points[k]);
            e.width = refill_width(m.filament_mm, len, layer.height, s, m.extruder);
        } else {
            e = src[stroke_src[m.source]];
            e.polyline = m.points;
        }
        out.push_back(std::move(e));
    }
    layer.paths = std::move(out);
}

}  // namespace

slicer::SliceResult slice_clean_color(const Model& model, const slicer::PrintSettings& s,
                                      const slicer::SliceOptions& o, const CleanColorParams& p,
                                      CleanColorFigures& fig) {
    slicer::SliceResult r;
    Stopwatch total, sw;
    const int ne = extruders_used(model);
    const std::vector<Vec2> off = extruder_offsets(s, ne);
    Model placed = slicer::place_on_bed(model, s, o.center, o.source_name);
    // Unturned, the azimuth probe's layers are the print's layers: sliced once.
    std::vector<slicer::Layer> probe;
    std::vector<std::string> warnings;
    bool sliced = false;
    if (p.azimuth) {
        probe = slicer::make_layers(placed, s, warnings);
        AzimuthResult a = optimize_azimuth(color_layers(probe, ne), off, p.azimuth_params);
        fig.azimuth_deg = a.best_deg;
        fig.interference_at_zero_mm3 = a.volume_at_zero;
        fig.interference_best_mm3 = a.volume_best;
        if (a.best_deg != 0) {
            // Turned about the centre of the regions' bounds, the centre azimuth.cpp measures.
            Vec2 c = layers_center(color_layers(probe, ne));
            for (Volume& v : placed.volumes) v.mesh.rotate_z(deg2rad(a.best_deg), {c.x, c.y, 0});
            placed = slicer::place_on_bed(placed, s, o.center, o.source_name);
        } else
            sliced = true;
        fig.seconds["azimuth"] = sw.seconds();
        sw.reset();
    }
    r.placed_bounds = placed.bounds();
    if (sliced) {
        r.layers = std::move(probe);
        r.warnings = std::move(warnings);
    } else
        r.layers = slicer::make_layers(placed, s, r.warnings);
    r.figures.seconds["slice"] = sw.seconds();
    sw.reset();
    slicer::make_toolpaths(r.layers, s);
    r.figures.seconds["toolpaths"] = sw.seconds();
    sw.reset();
    if (!p.ordering) slicer::order_layers(r.layers, s);

    const std::vector<ColorLayer> cl = color_layers(r.layers, ne);
    Rampart ramp;
    Bitmap mask;
    std::vector<Stroke> walls;
    if (p.rampart) {
        ramp = rampart(cl, p.rampart_params);
        RampartParams rp = p.rampart_params;
        rp.width = slicer::extrusion_width(s, slicer::Role::Perimeter, 0, false,
                                           slicer::first_layer_height(s));
        walls = rampart_strokes(ramp, off, rp);
        mask = channel_mask(ramp, rp.width, 0.1);
        fig.seconds["rampart"] = sw.seconds();
        sw.reset();
    }
    VisibilityGrid ao;
    const bool use_ao = p.planner && p.nav.seam == SeamMode::Occlusion;
    if (use_ao) {
        std::vector<const Mesh*> meshes;
        for (const Volume& v : placed.volumes) meshes.push_back(&v.mesh);
        ao = ambient_occlusion(meshes, p.visibility);
        fig.seconds["visibility"] = sw.seconds();
        sw.reset();
    }
    if (p.any()) {
        std::vector<PlannerStats> stats(r.layers.size());
        Progress progress("clean color", long(r.layers.size()));
        tbb::enumerable_thread_specific<LayerScratch> scratch;  // grid buffers per thread
        // The print paths as sliced, before planning rewrites them: the layer below's beads.
        std::vector<std::vector<Stroke>> beads(p.nav.printed_only ? r.layers.size() : 0);
        tbb::parallel_for(size_t(0), beads.size(), [&](size_t l) {
            for (const slicer::ExtrusionPath& e : r.layers[l].paths)
                if (!e.polyline.empty() && !e.travel) beads[l].push_back(to_stroke(e));
        });
        tbb::parallel_for(size_t(0), r.layers.size(), [&](size_t l) {
            plan_layer(r.layers[l], int(l), walls, p.rampart ? &ramp : nullptr,
                       p.rampart ? &mask : nullptr, off, cl[l].regions,
                       l > 0 ? &cl[l - 1].regions : nullptr,
                       l > 0 && !beads.empty() ? &beads[l - 1] : nullptr, p, s,
                       use_ao ? &ao : nullptr, stats[l], scratch.local());
            progress.advance();
        });
        for (const PlannerStats& st : stats) {
            fig.planner_nodes += st.nodes;
            fig.planner_edges += st.edges;
            fig.planner_settled += st.settled;
            fig.planner_fallbacks += st.fallbacks;
            fig.free_order_layers += st.free_order_kept;
        }
        fig.seconds["planner"] = sw.seconds();
        sw.reset();
    }
    r.figures.layers = int(r.layers.size());
    slicer::GcodeOptions go;
    go.date_time = o.date_time;
    go.source_name = o.source_name;
    go.generator = o.generator;
    slicer::GcodeOutput g = slicer::write_gcode(r.layers, s, go);
    r.gcode = std::move(g.text);
    r.figures.filament_mm = g.filament_mm;
    r.figures.print_time_s = g.print_time_s;
    r.figures.travel_mm = g.travel_mm;
    r.figures.seconds["gcode"] = sw.seconds();
    sw.reset();
    // Ooze metrics of what was written, by the same reader as any other slicer's G-code.
    GcodeProgram prog = parse_gcode(r.gcode, "output");
    OozeParams op;
    op.offsets = off;
    fig.ooze = analyze_ooze(prog, op);
    fig.rampart_filament_mm.assign(prog.filament_mm.size(), 0);
    fig.refill_filament_mm.assign(prog.filament_mm.size(), 0);
    for (const GcodeSegment& seg : prog.segments) {
        if (seg.type == "Rampart") fig.rampart_filament_mm[seg.tool] += seg.e;
        if (seg.type == "Refill") fig.refill_filament_mm[seg.tool] += seg.e;
    }
    fig.seconds["ooze_analysis"] = sw.seconds();
    r.figures.seconds["total"] = total.seconds();
    for (auto& [k, v] : fig.seconds) r.figures.seconds[k] = v;
    r.figures.seconds["total"] = total.seconds();
    return r;
}

}  // namespace fab::cleancolor
