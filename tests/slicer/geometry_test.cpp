// Slicing, perimeters, infill and support points on known shapes.
#include <gtest/gtest.h>

#include <cmath>

#include "core/mesh_io.h"
#include "slicer/flow.h"
#include "slicer/infill.h"
#include "slicer/mesh_slicer.h"
#include "slicer/perimeters.h"
#include "slicer/slice_pipeline.h"
#include "slicer/support_points.h"
#include "slicer/surfaces.h"
#include "test_util.h"

namespace fab::slicer {
namespace {

using test::box_mesh;

TEST(MeshSlicer, CubeLayersAreSquaresOfTheRightArea) {
    PrintSettings s;
    auto heights = layer_heights(20.0, s);
    // 0.35 + 65 * 0.3 = 19.85: the next mid-height (20.0) is not below the top
    ASSERT_EQ(heights.size(), 66u);
    EXPECT_NEAR(heights.back().first, 19.85, 1e-9);
    std::vector<double> zs;
    for (auto [z, h] : heights) zs.push_back(z - h / 2);
    SlicedMesh sm = slice_mesh(box_mesh({0, 0, 0}, {20, 20, 20}), zs);
    ASSERT_EQ(sm.layers.size(), 66u);
    for (const Paths& l : sm.layers) {
        ASSERT_EQ(l.size(), 1u);
        EXPECT_NEAR(area(l), 400.0, 1e-6);
        Bounds2 b = bounds(l);
        EXPECT_NEAR(b.min.x, 0, 1e-6);
        EXPECT_NEAR(b.max.y, 20, 1e-6);
    }
    EXPECT_EQ(sm.joined_gaps, 0);
}

TEST(MeshSlicer, TranslatedMeshGivesTheSameRegions) {  // metamorphic
    Mesh m = read_stl(std::string(FABSYNTH_SHARED_DATA) + "/meshes/prusa_bunny.stl");
    std::vector<double> zs;
    Bounds3 b = m.bounds();
    for (double z = b.min.z + 0.1; z < b.max.z; z += 1.7) zs.push_back(z);
    Mesh moved = m;
    moved.translate({17.25, -8.5, 0});
    SlicedMesh a = slice_mesh(m, zs), c = slice_mesh(moved, zs);
    for (size_t k = 0; k < zs.size(); ++k) {
        Paths back = translate(c.layers[k], {-17.25, 8.5});
        EXPECT_LT(area(symmetric_difference(a.layers[k], back)), 1e-3) << "z = " << zs[k];
        EXPECT_NEAR(area(a.layers[k]), area(c.layers[k]), 1e-3);
    }
}

// A plane through vertices: the octahedron's equator (|x| + |y| <= 1 at z = 1, area 2) is cut by
// the lower faces (its vertices count as above the plane); the upper ones lie wholly above it.
// Planes through the apexes cut nothing of area.
TEST(MeshSlicer, APlaneThroughARingOfVerticesCutsTheFacesBelowIt) {
    Mesh m;
    m.vertices = {{1, 0, 1}, {0, 1, 1}, {-1, 0, 1}, {0, -1, 1}, {0, 0, 0}, {0, 0, 2}};
    for (int k = 0; k < 4; ++k) {
        m.triangles.push_back({k, (k + 1) % 4, 5});
        m.triangles.push_back({(k + 1) % 4, k, 4});
    }
    const SlicedMesh sm = slice_mesh(m, {0.0, 0.5, 1.0, 1.5, 2.0});
    EXPECT_NEAR(area(sm.layers[1]), 0.5, 1e-9);
    EXPECT_NEAR(area(sm.layers[2]), 2.0, 1e-9);
    EXPECT_NEAR(area(sm.layers[3]), 0.5, 1e-9);
    EXPECT_NEAR(area(sm.layers[0]), 0.0, 1e-9);
    EXPECT_NEAR(area(sm.layers[4]), 0.0, 1e-9);
    EXPECT_EQ(sm.dropped_chains, 0);
}

TEST(MeshSlicer, OpenDuplicateAndDegenerateTrianglesAreHandled) {
    Mesh m = box_mesh({0, 0, 0}, {10, 10, 10});
    Mesh open = m;
    open.triangles.erase(open.triangles.begin() + 6);  // a hole in a side wall
    Mesh dup = m;
    dup.triangles.push_back(dup.triangles[7]);
    dup.vertices.push_back({5, 5, 5});
    dup.triangles.push_back({8, 8, 1});  // degenerate
    MeshSliceParams wide;
    wide.max_join_gap = 10;  // the missing triangle leaves a gap of 8 mm at z = 2
    SlicedMesh so = slice_mesh(open, {2.0, 5.0}, wide), sd = slice_mesh(dup, {2.0, 5.0});
    EXPECT_EQ(slice_mesh(open, {2.0}).dropped_chains, 1);  // default: too far to join, dropped
    EXPECT_GT(so.joined_gaps, 0);
    for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(area(so.layers[size_t(k)]), 100.0, 1e-6);
        EXPECT_NEAR(area(sd.layers[size_t(k)]), 100.0, 1e-6);
    }
}

TEST(Perimeters, LoopsAtPrusaSlicerOffsets) {
    PerimeterParams p;
    p.count = 3;
    p.external = {0.45, 0.2};
    p.perimeter = {0.45, 0.2};
    p.solid_spacing = p.perimeter.spacing();
    PerimeterResult r = make_perimeters({rectangle({0, 0}, {20, 20})}, p);
    ASSERT_EQ(r.loops.size(), 3u);
    const double s = 0.45 - 0.2 * (1 - kPi / 4);  // spacing
    const double inset[3] = {0.225, 0.225 + s, 0.225 + 2 * s};
    for (int k = 0; k < 3; ++k) {
        Bounds2 b = bounds(r.loops[size_t(k)].polyline);
        EXPECT_NEAR(b.min.x, inset[k], 1e-5);
        EXPECT_NEAR(b.max.y, 20 - inset[k], 1e-5);
        EXPECT_EQ(r.loops[size_t(k)].role, k == 0 ? Role::ExternalPerimeter : Role::Perimeter);
        EXPECT_TRUE(r.loops[size_t(k)].closed);
    }
    // infill: half a spacing inside the last loop, minus the 25 % overlap
    double fill_inset = inset[2] + s / 2 - 0.25 * (s / 2 + s / 2);
    EXPECT_NEAR(bounds(r.infill_area).min.x, fill_inset, 1e-5);
    // a 0.5 mm wall is too thin for any loop: no loops, no infill
    PerimeterResult thin = make_perimeters({rectangle({0, 0}, {0.5, 20})}, p);
    EXPECT_TRUE(thin.loops.empty());
}

double path_length(const std::vector<ExtrusionPath>& v) {
    double l = 0;
    for (const ExtrusionPath& e : v)
        for (size_t k = 1; k < e.polyline.size(); ++k)
            l += distance(e.polyline[k - 1], e.polyline[k]);
    return l;
}

// 0.45 mm lines at 0.2 mm; SupportMaterial's lines are not joined along the boundary.
InfillParams infill(FillPattern pattern, double density, Role role = Role::SupportMaterial) {
    InfillParams p;
    p.flow = {0.45, 0.2};
    p.pattern = pattern;
    p.density = density;
    p.angle_deg = 45;
    p.role = role;
    return p;
}

TEST(Infill, DensityGivesLineLength) {
    InfillParams p = infill(FillPattern::Rectilinear, 0.2);  // the lines' length alone
    Paths sq{rectangle({0, 0}, {40, 40})};
    double expected = 1600 / (p.flow.spacing() / 0.2);  // area / line pitch
    for (FillPattern f : {FillPattern::Rectilinear, FillPattern::Grid, FillPattern::Triangles,
                          FillPattern::Stars, FillPattern::Honeycomb}) {
        p.pattern = f;
        auto lines = fill_area(sq, p);
        EXPECT_NEAR(path_length(lines) / expected, 1.0, 0.06) << int(f);
        for (const ExtrusionPath& e : lines)
            for (const Vec2& q : e.polyline) EXPECT_NE(point_in_polygon(q, offset(sq, 1e-4)[0]), 0);
    }
}

TEST(Infill, SolidLinesJoinIntoOneZigZag) {
    Paths sq{rectangle({0, 0}, {40, 40})};
    const std::vector<ExtrusionPath> zigzag =
        fill_area(sq, infill(FillPattern::Rectilinear, 1, Role::SolidInfill));
    // Every line joined to its neighbour along the square (shortest link first left 26 pieces:
    // links that close no loop yet cut others off, undone by the other pairing along a side).
    ASSERT_EQ(zigzag.size(), 1u);
    // PrusaSlicer's FillRectilinear: lines and links on the square shrunk by half the (stretched)
    // spacing, so the beads cover the square edge to edge: length x spacing = area; the two free
    // ends run on to the square shrunk by a twentieth of the spacing.
    const double w = zigzag.front().width, h = zigzag.front().height;
    const double spacing = w - h * (1 - kPi / 4);
    EXPECT_NEAR(path_length(zigzag) * spacing / 1600, 1.0, 0.01);
    const Path& z = zigzag.front().polyline;
    const Path inner = offset(sq, -0.5 * spacing + 1e-4)[0];
    const Path outer = offset(sq, -0.05 * spacing + 1e-4)[0];
    for (size_t k = 1; k + 1 < z.size(); ++k) EXPECT_NE(point_in_polygon(z[k], inner), 0);
    for (const Vec2& q : {z.front(), z.back()}) {
        EXPECT_NE(point_in_polygon(q, outer), 0);
        EXPECT_EQ(point_in_polygon(q, offset(sq, -0.05 * spacing - 1e-4)[0]), 0);  // on it
    }
    // the spacing is stretched (at most 20 %) to a whole number of intervals across the square
    const double pitch = infill(FillPattern::Rectilinear, 1, Role::SolidInfill).flow.spacing();
    EXPECT_GE(spacing, pitch - 1e-9);
    EXPECT_LE(spacing, 1.2 * pitch);
    const double intervals = 40 * std::sqrt(2.0) / spacing;  // lines at 45 degrees
    EXPECT_NEAR(intervals, std::round(intervals), 1e-6);
}

TEST(Infill, SparseLinesAroundAHoleLeaveFewPieces) {
    // The tube of the heart example at the height of its band (a core of 10.5 mm, the band from
    // 21 mm): stars at 20 %. Joined shortest link first, the lines cut off by the hole ended as
    // pieces whose two ends sit side by side on the hole (4 pieces); the other pairing of the
    // ends around the hole joins them (2).
    Path hole = circle({0, 0}, 10.5, 128);
    std::reverse(hole.begin(), hole.end());
    const Paths tube{circle({0, 0}, 20, 128), hole};
    const std::vector<ExtrusionPath> fill =
        fill_area(tube, infill(FillPattern::Stars, 0.2, Role::InternalInfill));
    EXPECT_LE(fill.size(), 2u);
    const double lines = path_length(fill_area(tube, infill(FillPattern::Stars, 0.2)));
    EXPECT_GT(path_length(fill), lines);
    EXPECT_LT(path_length(fill), lines + 2 * kPi * (20 + 10.5));
}

// PrusaSlicer 2.5's prepare_infill on a 20 mm block (fill 18 x 18 mm, 12 layers of 0.2 mm):
// the first layer is bottom, the two above it solid (bottom_solid_layers = 3), the top layer top,
// the two below it solid, the first of those an internal bridge (it rests on sparse infill on
// both layers its 0.4 mm thread spans), sparse in between.
TEST(Surfaces, BlockShellsAsPrusaSlicer) {
    const size_t n = 12;
    std::vector<Paths> region(n, {rectangle({0, 0}, {20, 20})});
    std::vector<Paths> fill(n, {rectangle({1, 1}, {19, 19})});
    SurfaceParams p;
    for (size_t l = 0; l < n; ++l) p.print_z.push_back(0.2 * double(l + 1));
    std::vector<FillSurfaces> s = prepare_infill(region, region, fill, p);
    ASSERT_EQ(s.size(), n);
    EXPECT_NEAR(area(s[0].bottom), 324, 1e-6);
    for (size_t l : {size_t(1), size_t(2), n - 2})
        EXPECT_NEAR(area(s[l].internal_solid), 324, 1e-6);
    EXPECT_NEAR(area(s[n - 3].internal_bridge), 324, 1e-6);
    EXPECT_TRUE(s[n - 3].internal_solid.empty());
    EXPECT_NEAR(area(s[n - 1].top), 324, 1e-6);
    for (size_t l = 3; l + 3 < n; ++l) {
        EXPECT_NEAR(area(s[l].internal), 324, 1e-6) << l;
        EXPECT_TRUE(s[l].internal_solid.empty() && s[l].top.empty()) << l;
    }
}

// A step (a 10 x 20 block on a 20 x 20 one): the uncovered half of the lower block's last layer is
// top, grown 3 mm under the upper block (EXTERNAL_INFILL_MARGIN), and shells below it; sparse
// pieces are made solid when their fill surface, overlap included, is at most 70 mm^2.
TEST(Surfaces, TopGrowsThreeMillimetresAndSmallPiecesAreSolid) {
    const size_t n = 10;
    std::vector<Paths> region(n), fill(n);
    for (size_t l = 0; l < n; ++l) {
        region[l] = {l < 5 ? rectangle({0, 0}, {20, 20}) : rectangle({0, 0}, {10, 20})};
        fill[l] = offset(region[l], -1);
    }
    SurfaceParams p;
    for (size_t l = 0; l < n; ++l) p.print_z.push_back(0.2 * double(l + 1));
    std::vector<FillSurfaces> s = prepare_infill(region, region, fill, p);
    // layer 4: the slice-level top is x 10..20; in the fill (x 1..19) grown 3 mm to x 7
    EXPECT_NEAR(area(s[4].top), 12 * 18, 1e-6);
    EXPECT_NEAR(area(s[3].internal_solid) + area(s[3].internal_bridge), 12 * 18, 0.5);
    // a fill of 8 x 8 = 64 mm^2 is solid, 9 x 9 = 81 mm^2 sparse
    SliceSurfaces none;
    EXPECT_NEAR(area(external_surfaces({rectangle({0, 0}, {8, 8})}, none, false, p).internal_solid),
                64, 1e-6);
    EXPECT_NEAR(area(external_surfaces({rectangle({0, 0}, {9, 9})}, none, false, p).internal), 81,
                1e-6);
}

// The shells under a top surface as wide as a shell must be are its projection, not grown
// (PrusaSlicer's narrow-shell rule grows only parts narrower than 3 solid widths): a round hole
// on top of a block, of 120 seeded radii and vertex counts. The opening that finds the narrow
// parts grows back by the safety offset, else the zero-area slivers its rounding leaves along
// curved outlines grew into a 1.35 mm band (the gears' bridges x1.107 of PrusaSlicer's).
TEST(Surfaces, ShellsUnderWideTopsAreNotGrown) {
    const size_t n = 12;
    SurfaceParams p;
    for (size_t l = 0; l < n; ++l) p.print_z.push_back(0.2 * double(l + 1));
    auto shell = [](const FillSurfaces& f) {
        return area(f.internal_solid) + area(f.internal_bridge);
    };
    unsigned seed = 12345;
    auto rnd = [&] { return (seed = seed * 1103515245u + 12345u) / 4294967296.0; };
    for (int k = 0; k < 120; ++k) {
        const double r = 2 + 6 * rnd(), phase = 6.3 * rnd();
        const int m = 24 + int(200 * rnd());
        Path hole;
        for (int i = m; i-- > 0;) {  // clockwise: a hole
            double a = phase + 2 * kPi * i / m;
            hole.push_back({50 + r * std::cos(a), 50 + r * std::sin(a)});
        }
        std::vector<Paths> region(n), fill(n);
        for (size_t l = 0; l < n; ++l) {
            region[l] = {rectangle({30, 30}, {70, 70})};
            if (l >= 8) region[l].push_back(hole);
            fill[l] = offset(region[l], -0.8);
        }
        std::vector<FillSurfaces> s = prepare_infill(region, region, fill, p);
        const double top = area(s[7].top);
        ASSERT_GT(top, kPi * r * r) << k;
        EXPECT_NEAR(shell(s[6]), top, 0.002 * top) << k << " r " << r << " m " << m;
        EXPECT_NEAR(shell(s[5]), top, 0.002 * top) << k;
    }
}

// A bottom surface over air on a layer that is also top (a 1-layer membrane) is a bottom.
TEST(Surfaces, MembraneIsBottom) {
    std::vector<Paths> region = {{rectangle({0, 0}, {20, 20})},
                                 {rectangle({0, 0}, {40, 20})},
                                 {rectangle({0, 0}, {20, 20})}};
    std::vector<Paths> fill = {offset(region[0], -1), offset(region[1], -1), offset(region[2], -1)};
    SurfaceParams p;
    p.print_z = {0.2, 0.4, 0.6};
    std::vector<SliceSurfaces> t = slice_surface_types(region, region, p);
    EXPECT_NEAR(area(t[1].bottom), 400, 1e-6);
    EXPECT_NEAR(area(t[1].top), 0, 1e-6);
}

TEST(SupportPoints, NoneOnTheCubeSomeOnTheCuraSupportModel) {
    PrintSettings s;
    SliceOptions o;
    o.write_gcode = false;
    SliceResult cube = slice(test::model_of(box_mesh({0, 0, 0}, {20, 20, 20})), s, o);
    EXPECT_EQ(cube.figures.support_points, 0);
    Model m = read_model(std::string(FABSYNTH_SHARED_DATA) + "/meshes/cura_support.stl");
    SliceResult r = slice(m, s, o);
    EXPECT_GT(r.figures.support_points, 10);
    long sum = 0;
    for (int c : r.support_points_per_layer) sum += c;
    EXPECT_EQ(sum, r.figures.support_points);
    // every point lies on a layer above the first, on a path of that layer
    for (const Vec3& p : r.support_points) EXPECT_GT(p.z, r.layers[0].z);
}

TEST(SupportPoints, HangingSlabNeedsPointsAtMostTauApartOnItsPerimeter) {
    // a 20 x 20 slab from z = 5 over a 4 x 4 pillar: its first layer hangs in the air
    Model m = test::model_of(box_mesh({8, 8, 0}, {12, 12, 5}));
    m.volumes.push_back({"slab", 1, 0, box_mesh({0, 0, 5}, {20, 20, 6})});
    PrintSettings s;
    s.layer_height = 0.2;
    s.first_layer_height = {0.2, false};
    SliceOptions o;
    o.write_gcode = false;
    SliceResult r = slice(m, s, o);
    ASSERT_GT(r.figures.support_points, 0);
    int first_slab_layer = -1;
    for (size_t k = 0; k < r.layers.size(); ++k)
        if (r.layers[k].z > 5.0 + 1e-9) {
            first_slab_layer = int(k);
            break;
        }
    ASSERT_GE(first_slab_layer, 0);
    // only the first slab layer hangs; the perimeter (~78 mm) needs about 78 / 2 points
    EXPECT_GT(r.support_points_per_layer[size_t(first_slab_layer)], 30);
    for (size_t k = size_t(first_slab_layer) + 1; k < r.layers.size(); ++k)
        EXPECT_EQ(r.support_points_per_layer[k], 0);
}

}  // namespace
}  // namespace fab::slicer
