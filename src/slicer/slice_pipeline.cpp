#include "slicer/slice_pipeline.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/progress.h"
#include "slicer/avoid_crossing.h"
#include "slicer/flow.h"
#include "slicer/gcode_writer.h"
#include "slicer/infill.h"
#include "slicer/layer_regions.h"
#include "slicer/mesh_slicer.h"
#include "slicer/ordering.h"
#include "slicer/perimeters.h"
#include "slicer/skirt_brim.h"
#include "slicer/support_material.h"
#include "slicer/support_points.h"

namespace fab::slicer {

Model place_on_bed(Model model, const PrintSettings& s, bool center, const std::string& file) {
    long triangles = 0;
    for (const Volume& v : model.volumes) {
        triangles += long(v.mesh.triangles.size());
        for (const Vec3& p : v.mesh.vertices)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw InputError(file, "mesh '" + v.name + "' has a non-finite vertex coordinate");
        for (const auto& t : v.mesh.triangles)
            for (int i : t)
                if (i < 0 || size_t(i) >= v.mesh.vertices.size())
                    throw InputError(
                        file, "mesh '" + v.name + "' has a triangle with a bad vertex index");
    }
    if (triangles == 0) throw InputError(file, "the model has no triangles");
    // every object (3MF build item / AMF object) rests on the bed, as PrusaSlicer places them;
    // the volumes of one object keep their relative positions
    std::map<int, double> object_min_z;
    for (const Volume& v : model.volumes) {
        Bounds3 vb = v.mesh.bounds();
        auto [it, fresh] = object_min_z.try_emplace(v.object, vb.min.z);
        if (!fresh) it->second = std::min(it->second, vb.min.z);
    }
    for (Volume& v : model.volumes) v.mesh.translate({0, 0, -object_min_z[v.object]});
    Bounds3 b = model.bounds();
    if (b.size().z <= 1e-6) throw InputError(file, "the model is flat (zero height)");
    Bounds2 bed;
    for (const Vec2& p : s.bed_shape) bed.add(p);
    Vec3 shift{0, 0, -b.min.z};
    if (center) {
        Vec2 c = bed.center();
        shift.x = c.x - b.center().x;
        shift.y = c.y - b.center().y;
    }
    for (Volume& v : model.volumes) v.mesh.translate(shift);
    Path bed_poly(s.bed_shape.begin(), s.bed_shape.end());
    if (signed_area(bed_poly) < 0) bed_poly = reversed(bed_poly);
    for (const Volume& v : model.volumes) {
        Bounds3 vb = v.mesh.bounds();
        Vec2 o = s.tool_offset_mode == ToolOffsetMode::Software
                     ? per_extruder(s.extruder_offset, std::max(0, v.extruder - 1))
                     : Vec2{};
        for (Vec2 corner : {Vec2{vb.min.x, vb.min.y}, Vec2{vb.max.x, vb.min.y},
                            Vec2{vb.max.x, vb.max.y}, Vec2{vb.min.x, vb.max.y}}) {
            if (point_in_polygon(corner - o, bed_poly) == 0) {
                Vec3 sz = model.bounds().size();
                throw InputError(file, "the model (" + std::to_string(int(std::ceil(sz.x))) +
                                           " x " + std::to_string(int(std::ceil(sz.y))) +
                                           " mm) does not fit on the bed");
            }
        }
        if (vb.max.z > s.max_print_height + 1e-9)
            throw InputError(file, "the model is taller than max_print_height (" +
                                       std::to_string(int(s.max_print_height)) + " mm)");
    }
    return model;
}

std::vector<std::pair<double, double>> layer_heights(double object_height, const PrintSettings& s) {
    std::vector<std::pair<double, double>> out;
    double flh = first_layer_height(s);
    if (object_height <= 0) return out;
    out.push_back({flh, flh});
    double z = flh;
    const double h = s.layer_height;
    // PrusaSlicer: a layer is added while its mid-height is below the top of the object
    while (z + 0.5 * h < object_height - 1e-9) {
        z += h;
        out.push_back({z, h});
        if (out.size() > 1000000) break;
    }
    return out;
}

std::vector<Layer> make_layers(const Model& placed, const PrintSettings& s,
                               std::vector<std::string>& warnings) {
    Bounds3 b = placed.bounds();
    auto heights = layer_heights(b.max.z, s);
    std::vector<Layer> layers(heights.size());
    std::vector<double> zs(heights.size());
    for (size_t k = 0; k < heights.size(); ++k) {
        layers[k].index = int(k);
        layers[k].z = heights[k].first;
        layers[k].height = heights[k].second;
        zs[k] = layers[k].slice_z();
    }
    MeshSliceParams mp;
    mp.closing_radius = s.slice_closing_radius;
    std::vector<VolumeSlices> vols;
    for (const Volume& v : placed.volumes) {
        SlicedMesh sm = slice_mesh(v.mesh, zs, mp);
        if (sm.joined_gaps > 0 || sm.dropped_chains > 0)
            warnings.push_back(
                "mesh '" + v.name + "' is not closed: " + std::to_string(sm.joined_gaps) +
                " gaps closed, " + std::to_string(sm.dropped_chains) + " open contours dropped");
        vols.push_back({std::max(0, v.extruder - 1), std::move(sm.layers)});
    }
    RegionsResult rr = resolve_regions(vols, layers.size());
    if (rr.overlap_mm2 > 0.01)
        warnings.push_back("volumes of different extruders overlap (" +
                           std::to_string(int(std::round(rr.overlap_mm2))) +
                           " mm^2 summed over layers): the later volume wins");
    for (size_t k = 0; k < layers.size(); ++k) {
        layers[k].regions = std::move(rr.layers[k]);
        for (LayerRegion& r : layers[k].regions) {
            if (s.xy_size_compensation != 0) r.slices = offset(r.slices, s.xy_size_compensation);
            if (k == 0 && s.elefant_foot_compensation > 0)
                r.slices = offset(r.slices, -s.elefant_foot_compensation);
        }
    }
    return layers;
}

namespace {

Paths layer_union(const Layer& l) {
    Paths u;
    for (const LayerRegion& r : l.regions) u.insert(u.end(), r.slices.begin(), r.slices.end());
    return l.regions.size() > 1 ? normalize(u) : u;
}

struct IslandWork {
    int extruder, island;
    Paths fill;
};

}  // namespace

void make_toolpaths(std::vector<Layer>& layers, const PrintSettings& s) {
    const size_t n = layers.size();
    std::vector<Paths> all(n), top(n), bottom(n);
    tbb::parallel_for(size_t(0), n, [&](size_t l) { all[l] = layer_union(layers[l]); });
    tbb::parallel_for(size_t(0), n, [&](size_t l) {
        top[l] = l + 1 < n ? difference(all[l], all[l + 1]) : all[l];
        bottom[l] = l > 0 ? difference(all[l], all[l - 1]) : all[l];
    });
    // perimeters, per island
    std::vector<std::vector<IslandWork>> work(n);
    tbb::parallel_for(size_t(0), n, [&](size_t l) {
        Layer& layer = layers[l];
        int island = 0;
        for (const LayerRegion& r : layer.regions) {
            PerimeterParams pp;
            pp.count = s.perimeters;
            pp.external = role_flow(s, Role::ExternalPerimeter, r.extruder, layer);
            pp.perimeter = role_flow(s, Role::Perimeter, r.extruder, layer);
            pp.solid_spacing = role_flow(s, Role::SolidInfill, r.extruder, layer).spacing();
            pp.infill_overlap = s.infill_overlap;
            pp.thin_walls = s.thin_walls;
            pp.nozzle = per_extruder(s.nozzle_diameter, r.extruder);
            pp.gap_fill = s.gap_fill_enabled;
            pp.extruder = r.extruder;
            for (const PolygonWithHoles& part : to_polygons(r.slices)) {
                PerimeterResult pr = make_perimeters(to_paths({part}), pp);
                for (ExtrusionPath& e : pr.loops)
                    e.island = island, layer.paths.push_back(std::move(e));
                for (ExtrusionPath& e : pr.thin_walls)
                    e.island = island, layer.paths.push_back(std::move(e));
                for (ExtrusionPath& e : pr.gap_fill)
                    e.island = island, layer.paths.push_back(std::move(e));
                work[l].push_back({r.extruder, island, std::move(pr.infill_area)});
                ++island;
            }
        }
    });
    // top and bottom surfaces grow into the infill by PrusaSlicer's EXTERNAL_INFILL_MARGIN
    // (3 mm) so that they are anchored; solid shells project the grown surfaces
    constexpr double kExternalMargin = 3.0;
    // (the surfaces are those of the fill areas: slivers under the perimeters do not count)
    std::vector<Paths> top_grown(n), bottom_grown(n);
    tbb::parallel_for(size_t(0), n, [&](size_t l) {
        Paths fill;
        for (const IslandWork& w : work[l]) fill.insert(fill.end(), w.fill.begin(), w.fill.end());
        if (work[l].size() > 1) fill = normalize(fill);
        auto grow = [&](const Paths& surface) {
            Paths here = intersection(fill, surface);
            here = offset(offset(here, -0.05), 0.05);
            return here.empty() ? here : intersection(offset(here, kExternalMargin), fill);
        };
        top_grown[l] = grow(top[l]);
        bottom_grown[l] = l == 0 ? fill : grow(bottom[l]);
    });
    std::vector<std::vector<SurfaceClasses>> classes(n);
    tbb::parallel_for(size_t(0), n, [&](size_t l) {
        Paths shell;
        for (int j = 0; j < s.top_solid_layers && l + size_t(j) < n; ++j)
            shell.insert(shell.end(), top_grown[l + size_t(j)].begin(),
                         top_grown[l + size_t(j)].end());
        for (int j = 0; j < s.bottom_solid_layers && size_t(j) <= l; ++j)
            shell.insert(shell.end(), bottom_grown[l - size_t(j)].begin(),
                         bottom_grown[l - size_t(j)].end());
        shell = normalize(shell);
        double sp = role_flow(s, Role::Perimeter, 0, layers[l]).spacing();
        double overlap = s.perimeters > 0 ? s.infill_overlap.of(sp) : 0;
        for (const IslandWork& w : work[l])
            classes[l].push_back(classify_fill(w.fill, top_grown[l], bottom_grown[l], shell,
                                               s.fill_density, s.solid_infill_below_area, l == 0,
                                               overlap));
    });
    // solid infill resting on sparse infill is printed as a bridge (PrusaSlicer's bridge over
    // infill)
    if (s.fill_density < 0.9999) {
        std::vector<Paths> sparse(n);
        for (size_t l = 0; l < n; ++l)
            for (const SurfaceClasses& c : classes[l])
                sparse[l].insert(sparse[l].end(), c.sparse.begin(), c.sparse.end());
        tbb::parallel_for(size_t(1), std::max<size_t>(n, 1), [&](size_t l) {
            if (sparse[l - 1].empty()) return;
            for (SurfaceClasses& c : classes[l]) {
                if (c.solid.empty()) continue;
                Paths over = intersection(c.solid, sparse[l - 1]);
                over = offset(offset(over, -0.2), 0.2);
                if (area(over) < 1.0) continue;
                c.solid = difference(c.solid, over);
                c.bridge = unite(c.bridge, over);
            }
        });
    }
    tbb::parallel_for(size_t(0), n, [&](size_t l) {
        Layer& layer = layers[l];
        for (size_t k = 0; k < work[l].size(); ++k) {
            const IslandWork& w = work[l][k];
            const SurfaceClasses& c = classes[l][k];
            auto add = [&](const Paths& area, Role role, FillPattern pattern, double density,
                           double angle) {
                if (area.empty()) return;
                InfillParams ip;
                ip.pattern = pattern;
                ip.density = density;
                ip.angle_deg = angle;
                ip.flow = role_flow(s, role, w.extruder, layer);
                ip.role = role;
                ip.extruder = w.extruder;
                ip.layer_index = int(l);
                for (ExtrusionPath& e : fill_area(area, ip)) {
                    e.island = w.island;
                    layer.paths.push_back(std::move(e));
                }
            };
            add(c.top, Role::TopSolidInfill, s.top_fill_pattern, 1.0, s.fill_angle);
            if (!c.bridge.empty()) {
                double angle =
                    s.bridge_angle != 0 ? s.bridge_angle : bridge_angle(c.bridge, all[l - 1]);
                add(c.bridge, Role::BridgeInfill, FillPattern::Line, 1.0, angle);
            }
            add(c.solid, Role::SolidInfill,
                l == 0 ? s.bottom_fill_pattern : FillPattern::Rectilinear, 1.0, s.fill_angle);
            add(c.sparse, Role::InternalInfill, s.fill_pattern, s.fill_density, s.fill_angle);
        }
    });
    // skirt and brim, by the first extruder used on the first layer
    if (n > 0 && !layers[0].regions.empty()) {
        int ex = layers[0].regions.front().extruder;
        Flow f = role_flow(s, Role::SkirtBrim, ex, layers[0]);
        std::vector<ExtrusionPath> brim = make_brim(all[0], s, f, ex);
        Paths footprint;
        for (size_t l = 0; l < n && l < size_t(std::max(1, s.skirt_height)); ++l)
            footprint.insert(footprint.end(), all[l].begin(), all[l].end());
        if (!brim.empty()) footprint = offset(all[0], s.brim_width);
        Bounds2 bed;
        for (const Vec2& p : s.bed_shape) bed.add(p);
        for (size_t l = 0; l < n && l < size_t(std::max(0, s.skirt_height)); ++l) {
            Flow fl = role_flow(s, Role::SkirtBrim, ex, layers[l]);
            std::vector<ExtrusionPath> skirt = make_skirt(footprint, s, fl, ex);
            std::vector<ExtrusionPath> keep;
            for (ExtrusionPath& e : skirt) {  // loops off the bed are dropped
                Bounds2 b = bounds(e.polyline);
                if (b.min.x >= bed.min.x && b.min.y >= bed.min.y && b.max.x <= bed.max.x &&
                    b.max.y <= bed.max.y)
                    keep.push_back(std::move(e));
            }
            if (l == 0) keep.insert(keep.end(), brim.begin(), brim.end());
            layers[l].paths.insert(layers[l].paths.begin(), keep.begin(), keep.end());
        }
    }
}

void order_layers(std::vector<Layer>& layers, const PrintSettings& s) {
    OrderState st;
    Bounds2 bed;
    for (const Vec2& p : s.bed_shape) bed.add(p);
    st.position = bed.min;
    if (!layers.empty() && !layers[0].paths.empty()) st.extruder = layers[0].paths.front().extruder;
    for (Layer& l : layers) order_layer(l, s, st);
}

SliceResult slice(const Model& model, const PrintSettings& s, const SliceOptions& o) {
    SliceResult r;
    Stopwatch total, sw;
    Model placed = place_on_bed(model, s, o.center, o.source_name);
    r.placed_bounds = placed.bounds();
    r.layers = make_layers(placed, s, r.warnings);
    r.figures.seconds["slice"] = sw.seconds();
    sw.reset();
    make_toolpaths(r.layers, s);
    r.figures.seconds["toolpaths"] = sw.seconds();
    sw.reset();
    if (o.support_points || s.support_material) {
        SupportPointParams sp;
        sp.nozzle_diameter = per_extruder(s.nozzle_diameter, 0);
        SupportPoints pts = detect_support_points(r.layers, sp);
        r.support_points = std::move(pts.points);
        r.support_points_per_layer = std::move(pts.per_layer);
        r.figures.support_points = long(r.support_points.size());
        r.figures.seconds["support_points"] = sw.seconds();
        sw.reset();
    }
    if (s.support_material) {
        add_support_material(r.layers, r.support_points, s);
        r.figures.seconds["support_material"] = sw.seconds();
        sw.reset();
    }
    if (o.after_toolpaths) o.after_toolpaths(r.layers, s);
    order_layers(r.layers, s);
    if (s.avoid_crossing_perimeters && !r.layers.empty()) {
        // inside the centre line of the external perimeter, where its loops start and end
        Layer normal;
        normal.index = 1;
        normal.height = s.layer_height;
        double w = role_flow(s, Role::ExternalPerimeter, 0, normal).width;
        AvoidCrossingFigures ac = avoid_crossing_perimeters(r.layers, 0.5 * w - 0.02);
        r.figures.routed_travels = ac.routed;
    }
    r.figures.seconds["ordering"] = sw.seconds();
    sw.reset();
    r.figures.layers = int(r.layers.size());
    if (o.write_gcode) {
        GcodeOptions go;
        go.date_time = o.date_time;
        go.source_name = o.source_name;
        go.generator = o.generator;
        GcodeOutput g = write_gcode(r.layers, s, go);
        r.gcode = std::move(g.text);
        r.figures.filament_mm = g.filament_mm;
        r.figures.print_time_s = g.print_time_s;
        r.figures.travel_mm = g.travel_mm;
        r.figures.seconds["gcode"] = sw.seconds();
    }
    r.figures.seconds["total"] = total.seconds();
    return r;
}

}  // namespace fab::slicer
