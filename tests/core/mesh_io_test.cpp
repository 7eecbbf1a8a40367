// Mesh reading and writing: round trips with identical geometry, ASCII STL, the shared meshes
// with the facet counts PrusaSlicer 2.5.0 reports for them (bench/compare_info.sh), and invalid
// input, which must throw InputError naming the file.
#include "core/mesh_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/zip_writer.h"
#include "test_util.h"

using namespace fab;
using fab::test::cube;
using fab::test::ScratchDir;

namespace {

const std::string kMeshes = std::string(FABSYNTH_SHARED_DATA) + "/meshes/";

// A binary STL of the given triangles (normal left zero).
std::string binary_stl(const std::vector<std::array<float, 9>>& tris, std::uint32_t declared) {
    std::string b(80, ' ');
    b.append(reinterpret_cast<const char*>(&declared), 4);
    for (const auto& t : tris) {
        b.append(12, '\0');
        b.append(reinterpret_cast<const char*>(t.data()), 36);
        b.append(2, '\0');
    }
    return b;
}

// Expects `f` to throw InputError whose file() is `file`.
template <class F>
void expect_input_error(F f, const std::string& file, const std::string& message_part = "") {
    try {
        f();
        ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError& e) {
        EXPECT_EQ(e.file().substr(0, file.size()), file) << e.line();
        EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
    }
}

// Same triangles, corner by corner, at the same positions (`to_float`: as stored in an STL).
void expect_same_geometry(const Mesh& got, const Mesh& want, bool to_float) {
    ASSERT_EQ(got.triangles.size(), want.triangles.size());
    for (size_t t = 0; t < want.triangles.size(); ++t)
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) {
                double w = want.vertices[want.triangles[t][c]][k];
                EXPECT_EQ(got.vertices[got.triangles[t][c]][k], to_float ? double(float(w)) : w);
            }
}

Mesh shifted_cube() {
    Mesh m = cube(10.0, {1.25, -3.5, 0.1});  // coordinates that are not exact in float
    m.vertices[7] = {11.3, 6.6, 10.1};
    return m;
}

}  // namespace

TEST(MeshIO, VolumeOfTenMillimetreCube) {
    Mesh m = cube(10.0);
    EXPECT_DOUBLE_EQ(m.volume(), 1000.0);
    EXPECT_DOUBLE_EQ(m.surface_area(), 600.0);
    EXPECT_TRUE(check_mesh(m).watertight());
}

TEST(MeshIO, BinaryStlRoundTripIsIdenticalInFloat) {
    ScratchDir dir;
    Mesh m = shifted_cube();
    write_stl(dir.file("c.stl"), m);
    Mesh r = read_stl(dir.file("c.stl"));
    EXPECT_EQ(r.vertices.size(), m.vertices.size());  // the 36 corners merge back to 8
    expect_same_geometry(r, m, true);
}

TEST(MeshIO, ObjRoundTripIsIdentical) {
    ScratchDir dir;
    Mesh m = cube(20.0);  // written with 6 decimals: exact for these coordinates
    write_obj(dir.file("c.obj"), m);
    Model r = read_obj(dir.file("c.obj"));
    ASSERT_EQ(r.volumes.size(), 1u);
    EXPECT_EQ(r.volumes[0].mesh.vertices.size(), 8u);
    expect_same_geometry(r.volumes[0].mesh, m, false);
}

TEST(MeshIO, ThreeMfRoundTripKeepsGeometryVolumesAndExtruders) {
    ScratchDir dir;
    Model model;
    model.volumes.push_back({"left & <a>", 1, shifted_cube()});
    model.volumes.push_back({"right", 3, cube(5.0, {30, 0, 0})});
    model.volumes.push_back({"other object", 2, cube(1.0 / 3.0, {0, 40, 0}), 1});
    write_3mf(dir.file("m.3mf"), model);
    Model r = read_3mf(dir.file("m.3mf"));
    ASSERT_EQ(r.volumes.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(r.volumes[k].name, model.volumes[k].name);
        EXPECT_EQ(r.volumes[k].extruder, model.volumes[k].extruder);
        EXPECT_EQ(r.volumes[k].object, model.volumes[k].object);
        EXPECT_EQ(r.volumes[k].mesh.vertices, model.volumes[k].mesh.vertices);  // bit-exact doubles
        EXPECT_EQ(r.volumes[k].mesh.triangles, model.volumes[k].mesh.triangles);
    }
    EXPECT_EQ(make_3mf(model), read_file(dir.file("m.3mf")));  // same model, same bytes
}

TEST(MeshIO, AsciiStl) {
    std::string text =
        "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
        "   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
        "   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
    Mesh m = parse_stl(text, "t.stl");
    EXPECT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.vertices.size(), 4u);  // shared corners merged
    EXPECT_DOUBLE_EQ(m.surface_area(), 1.0);
}

TEST(MeshIO, BinaryStlStartingWithSolidIsBinary) {
    std::string b = binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 1);
    b.replace(0, 5, "solid");
    EXPECT_EQ(parse_stl(b, "s.stl").triangles.size(), 1u);
}

// Facet counts as printed by `prusa-slicer --info` 2.5.0 for the files in ../shared/data/meshes.
TEST(MeshIO, SharedMeshesLoadWithPrusaSlicerFacetCounts) {
    const std::pair<const char*, size_t> expected[] = {
        {"cura_support.stl", 2808},      {"cura_testModel.stl", 564},
        {"prusa_bunny.stl", 292},        {"prusa_torus.stl", 3072},
        {"slic3r_spikey_top.stl", 2730}, {"prusa_20mm_cube.obj", 12},
        {"prusa_A.obj", 1246},           {"prusa_two_hollow_squares.obj", 96},
        {"dual/dual_checker_a.stl", 48}, {"dual/dual_checker_b.stl", 48},
        {"dual/dual_cyl_a.stl", 220},    {"dual/dual_cyl_b.stl", 220},
        {"3mfc_cube_gears.3mf", 25692}};  // 17 objects; `grep -c '<triangle ' 3D/3dmodel.model`
    for (const auto& [file, facets] : expected) {
        Model m = read_model(kMeshes + file);
        size_t n = 0;
        for (const Volume& v : m.volumes) n += v.mesh.triangles.size();
        EXPECT_EQ(n, facets) << file;
    }
}

TEST(MeshIO, TwentyMillimetreCubeObj) {
    Model m = read_model(kMeshes + "prusa_20mm_cube.obj");
    ASSERT_EQ(m.volumes.size(), 1u);
    EXPECT_NEAR(m.volumes[0].mesh.volume(), 8000.0, 1e-9);
    EXPECT_TRUE(check_mesh(m.volumes[0].mesh).watertight());
}

TEST(MeshIO, ThreeMfBuildTransformsAreApplied) {
    Model m = read_model(kMeshes + "3mfc_cube_gears.3mf");
    ASSERT_EQ(m.volumes.size(), 17u);
    EXPECT_EQ(m.volumes[0].name, "gear 1");
    EXPECT_EQ(m.volumes[16].object, 16);
    EXPECT_EQ(m.volumes[0].mesh.triangles.size(), 3484u);
    // Every item is moved by (-1.23762, 1.20238, -20.0108); the lowest vertex z in the file
    // is 22.2587.
    EXPECT_NEAR(m.bounds().min.z, 22.2587 - 20.0108, 1e-9);
    // PrusaSlicer: volume = 24815.101562 (single precision).
    EXPECT_NEAR(m.volumes[0].mesh.volume(), 24815.1, 0.05);
    for (const Volume& v : m.volumes) EXPECT_TRUE(check_mesh(v.mesh).watertight()) << v.name;
}

TEST(MeshIO, EmptyFilesAreInputErrors) {
    ScratchDir dir;
    for (const char* name : {"e.stl", "e.obj", "e.3mf", "e.amf"}) {
        std::string path = dir.write(name, "");
        expect_input_error([&] { read_model(path); }, path);
    }
}

TEST(MeshIO, TruncatedBinaryStl) {
    std::string b = binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 1}}, 2);
    b.resize(b.size() - 7);
    expect_input_error([&] { parse_stl(b, "t.stl"); }, "t.stl", "truncated");
    expect_input_error([&] { parse_stl(b.substr(0, 60), "h.stl"); }, "h.stl", "truncated");
}

TEST(MeshIO, NanCoordinates) {
    float nan = std::numeric_limits<float>::quiet_NaN();
    expect_input_error(
        [&] {
            parse_stl(binary_stl({{0, 0, 0, nan, 0, 0, 0, 1, 0}}, 1), "n.stl");
        },
        "n.stl", "non-finite");
    expect_input_error([&] { parse_obj("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "n.obj"); },
                       "n.obj");
    std::string ascii = "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex inf 0 0\n";
    expect_input_error([&] { parse_stl(ascii, "n2.stl"); }, "n2.stl");
}

TEST(MeshIO, ZeroTriangles) {
    expect_input_error([&] { parse_stl(binary_stl({}, 0), "z.stl"); }, "z.stl", "no triangles");
    expect_input_error([&] { parse_stl("solid x\nendsolid x\n", "z2.stl"); }, "z2.stl",
                       "no triangles");
    expect_input_error([&] { parse_obj("v 0 0 0\n", "z.obj"); }, "z.obj", "no faces");
    Model empty;
    expect_input_error([&] { parse_3mf(make_3mf(empty), "z.3mf"); }, "z.3mf", "no build items");
}

TEST(MeshIO, ObjBadIndex) {
    expect_input_error([&] { parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "b.obj"); },
                       "b.obj:4", "out of range");
    expect_input_error([&] { parse_obj("v 0 0 0\nf 1 x 1\n", "b2.obj"); }, "b2.obj:2", "malformed");
    expect_input_error([&] { parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 -4 2\n", "b3.obj"); },
                       "b3.obj:4");
}

TEST(MeshIO, UnknownExtension) {
    expect_input_error([] { read_model("/tmp/x.ply"); }, "/tmp/x.ply", "unknown mesh format");
}

TEST(MeshIO, ZipBombAndCorruptArchivesNameTheFile) {
    ScratchDir dir;
    // A 3MF whose model part is 4 MB of spaces: deflates 1025:1, refused before inflating.
    std::string bomb =
        dir.write("bomb.3mf", make_zip({{"3D/3dmodel.model", std::string(4 << 20, ' ')}}));
    expect_input_error([&] { read_model(bomb); }, bomb, "compression ratio over 1000");
    Model m;
    m.volumes.push_back({"c", 1, cube()});
    std::string good = make_3mf(m);
    std::string cut = dir.write("cut.3mf", good.substr(0, good.size() / 2));
    expect_input_error([&] { read_model(cut); }, cut, "ZIP");
    std::string flipped = good;
    flipped[flipped.find("3D/3dmodel.model") + 40] ^= 0x20;  // inside the model's deflate stream
    std::string bad = dir.write("bad.3mf", flipped);
    expect_input_error([&] { read_model(bad); }, bad, "corrupt ZIP archive");
    std::string amf = dir.write("cut.amf", "<?xml version=\"1.0\"?><amf><object id=\"0\"><mesh>");
    expect_input_error([&] { read_model(amf); }, amf, "truncated XML");
}
