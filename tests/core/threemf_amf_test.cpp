// 3MF (components, transforms, units, PrusaSlicer volumes) and AMF (plain, zipped, extruders,
// instances) on small hand-written files, and the XML tokenizer they share.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/mesh_io.h"
#include "core/xml_lite.h"
#include "core/zip_reader.h"
#include "core/zip_writer.h"

using namespace fab;

namespace {

// A unit tetrahedron (volume 1/6) as 3MF <mesh> XML.
const std::string kTetra =
    "<mesh><vertices><vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"1\" y=\"0\" z=\"0\"/>"
    "<vertex x=\"0\" y=\"1\" z=\"0\"/><vertex x=\"0\" y=\"0\" z=\"1\"/></vertices><triangles>"
    "<triangle v1=\"0\" v2=\"2\" v3=\"1\"/><triangle v1=\"0\" v2=\"1\" v3=\"3\"/>"
    "<triangle v1=\"0\" v2=\"3\" v3=\"2\"/><triangle v1=\"1\" v2=\"2\" "
    "v3=\"3\"/></triangles></mesh>";

std::string three_mf(const std::string& resources_and_build, const std::string& unit = "millimeter",
                     const std::string& config = "") {
    std::string model = "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<model unit=\"" + unit +
                        "\" xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">" +
                        resources_and_build + "</model>";
    std::vector<ZipFile> files = {{"3D/3dmodel.model", model}};
    if (!config.empty()) files.push_back({"Metadata/Slic3r_PE_model.config", config});
    return make_zip(files);
}

std::string error_of(const std::string& bytes, bool amf = false, const MeshReadLimits& lim = {}) {
    try {
        amf ? parse_amf(bytes, "m.x", lim) : parse_3mf(bytes, "m.x", lim);
    } catch (const InputError& e) {
        EXPECT_EQ(e.file().substr(0, 3), "m.x");
        return e.what();
    }
    return "";
}

}  // namespace

TEST(ThreeMf, ComponentsAndBuildTransformsCompose) {
    // Object 2 holds object 1 twice: as is and scaled x2 then moved +10 in x; the build item
    // moves everything +5 in z.
    std::string bytes = three_mf(
        "<resources><object id=\"1\" name=\"tet\">" + kTetra +
        "</object><object id=\"2\" name=\"pair\"><components><component objectid=\"1\"/>"
        "<component objectid=\"1\" transform=\"2 0 0 0 2 0 0 0 2 10 0 0\"/></components></object>"
        "</resources><build><item objectid=\"2\" transform=\"1 0 0 0 1 0 0 0 1 0 0 5\"/></build>");
    Model m = parse_3mf(bytes, "c.3mf");
    ASSERT_EQ(m.volumes.size(), 2u);
    EXPECT_EQ(m.volumes[0].object, 0);
    EXPECT_EQ(m.volumes[1].object, 0);
    EXPECT_NEAR(m.volumes[0].mesh.volume(), 1.0 / 6, 1e-12);
    EXPECT_NEAR(m.volumes[1].mesh.volume(), 8.0 / 6, 1e-12);
    Bounds3 b = m.bounds();
    EXPECT_EQ(b.min, Vec3(0, 0, 5));
    EXPECT_EQ(b.max, Vec3(12, 2, 7));
}

TEST(ThreeMf, MirrorKeepsVolumePositiveAndUnitsScale) {
    std::string bytes = three_mf("<resources><object id=\"1\">" + kTetra +
                                     "</object></resources><build><item objectid=\"1\" "
                                     "transform=\"-1 0 0 0 1 0 0 0 1 0 0 0\"/></build>",
                                 "centimeter");
    Model m = parse_3mf(bytes, "u.3mf");
    EXPECT_NEAR(m.volumes[0].mesh.volume(), 1000.0 / 6, 1e-9);  // 1 cm tetrahedron in mm³
    EXPECT_EQ(m.bounds().min.x, -10.0);
}

TEST(ThreeMf, PrusaSlicerConfigSplitsVolumesWithExtruders) {
    // One object of two tetrahedra (8 triangles): triangles 0-3 extruder 2, 4-7 the object's (3).
    std::string mesh2 = kTetra;
    std::string second = kTetra.substr(kTetra.find("<vertex "),
                                       kTetra.find("</vertices>") - kTetra.find("<vertex "));
    for (char& c : second)
        if (c == '0') c = '5';  // a second tetrahedron, away from the first
    mesh2.insert(mesh2.find("</vertices>"), second);
    mesh2.insert(mesh2.find("</triangles>"),
                 "<triangle v1=\"4\" v2=\"6\" v3=\"5\"/><triangle v1=\"4\" v2=\"5\" v3=\"7\"/>"
                 "<triangle v1=\"4\" v2=\"7\" v3=\"6\"/><triangle v1=\"5\" v2=\"6\" v3=\"7\"/>");
    std::string config =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<config><object id=\"1\" "
        "instances_count=\"1\">"
        "<metadata type=\"object\" key=\"extruder\" value=\"3\"/>"
        "<volume firstid=\"0\" lastid=\"3\"><metadata type=\"volume\" key=\"name\" value=\"red\"/>"
        "<metadata type=\"volume\" key=\"extruder\" value=\"2\"/></volume>"
        "<volume firstid=\"4\" lastid=\"7\"><metadata type=\"volume\" key=\"extruder\" "
        "value=\"0\"/>"
        "</volume></object></config>";
    Model m = parse_3mf(three_mf("<resources><object id=\"1\" name=\"two\">" + mesh2 +
                                     "</object></resources><build><item objectid=\"1\"/></build>",
                                 "millimeter", config),
                        "p.3mf");
    ASSERT_EQ(m.volumes.size(), 2u);
    EXPECT_EQ(m.volumes[0].name, "red");
    EXPECT_EQ(m.volumes[0].extruder, 2);
    EXPECT_EQ(m.volumes[1].name, "two");
    EXPECT_EQ(m.volumes[1].extruder, 3);
    EXPECT_EQ(m.volumes[0].mesh.vertices.size(), 4u);
    EXPECT_EQ(m.volumes[1].mesh.vertices.size(), 4u);
    EXPECT_EQ(m.volumes[1].mesh.triangles[0], (std::array<int, 3>{0, 2, 1}));
}

TEST(ThreeMf, MalformedModelsAreInputErrors) {
    const std::string item = "</resources><build><item objectid=\"1\"/></build>";
    EXPECT_NE(error_of(three_mf("<resources><object id=\"1\">" + kTetra + "</object>" +
                                "</resources><build><item objectid=\"7\"/></build>"))
                  .find("missing object 7"),
              std::string::npos);
    std::string bad_index = kTetra;
    bad_index.replace(bad_index.find("v3=\"1\""), 6, "v3=\"4\"");
    EXPECT_NE(error_of(three_mf("<resources><object id=\"1\">" + bad_index + "</object>" + item))
                  .find("out of range"),
              std::string::npos);
    std::string nan = kTetra;
    nan.replace(nan.find("x=\"1\""), 5, "x=\"nan\"");
    EXPECT_NE(error_of(three_mf("<resources><object id=\"1\">" + nan + "</object>" + item))
                  .find("finite"),
              std::string::npos);
    EXPECT_NE(
        error_of(three_mf("<resources><object id=\"1\"><components><component objectid=\"1\"/>"
                          "</components></object>" +
                          item))
            .find("contains itself"),
        std::string::npos);
    EXPECT_NE(error_of(three_mf("<resources><object id=\"1\">" + kTetra + item, "millimeter"))
                  .find("line 3"),
              std::string::npos);  // </object> missing: tags do not match
    EXPECT_NE(error_of(make_zip({{"other.txt", "x"}})).find("no model part"), std::string::npos);
    EXPECT_NE(error_of("solid x").find("not a ZIP"), std::string::npos);
}

TEST(ThreeMf, ComponentFanOutIsCapped) {
    // Each level holds the one below twice: 2^20 copies of a tetrahedron without the cap.
    std::string res = "<resources><object id=\"0\">" + kTetra + "</object>";
    for (int k = 1; k <= 20; ++k)
        res += "<object id=\"" + std::to_string(k) + "\"><components><component objectid=\"" +
               std::to_string(k - 1) + "\"/><component objectid=\"" + std::to_string(k - 1) +
               "\"/></components></object>";
    res += "</resources><build><item objectid=\"20\"/></build>";
    MeshReadLimits lim;
    lim.max_triangles = 100'000;
    EXPECT_NE(error_of(three_mf(res), false, lim).find("too many triangles"), std::string::npos);
    // The same tree over an object without triangles: 2^30 placements, none adding triangles.
    std::string empty = "<resources><object id=\"0\"><mesh><vertices/><triangles/></mesh></object>";
    for (int k = 1; k <= 30; ++k)
        empty += "<object id=\"" + std::to_string(k) + "\"><components><component objectid=\"" +
                 std::to_string(k - 1) + "\"/><component objectid=\"" + std::to_string(k - 1) +
                 "\"/></components></object>";
    empty += "</resources><build><item objectid=\"30\"/></build>";
    EXPECT_NE(error_of(three_mf(empty)).find("over 1000000 component placements"),
              std::string::npos);
}

TEST(Amf, PlainAndZippedWithExtrudersAndInstances) {
    std::string amf =
        "<?xml version=\"1.0\"?><amf unit=\"millimeter\"><object id=\"0\">"
        "<metadata type=\"name\">obj</metadata><metadata "
        "type=\"slic3r.extruder\">2</metadata><mesh><vertices>";
    const char* v[4] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1"};
    for (const char* p : v) {
        double x, y, z;
        std::sscanf(p, "%lf %lf %lf", &x, &y, &z);
        amf += "<vertex><coordinates><x>" + std::to_string(x) + "</x><y>" + std::to_string(y) +
               "</y><z>" + std::to_string(z) + "</z></coordinates></vertex>";
    }
    amf += "</vertices>";
    const int tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (int vol = 0; vol < 2; ++vol) {
        amf += "<volume>";
        if (vol == 0) amf += "<metadata type=\"slic3r.extruder\">4</metadata>";
        for (int t = 2 * vol; t < 2 * vol + 2; ++t)
            amf += "<triangle><v1>" + std::to_string(tris[t][0]) + "</v1><v2>" +
                   std::to_string(tris[t][1]) + "</v2><v3>" + std::to_string(tris[t][2]) +
                   "</v3></triangle>";
        amf += "</volume>";
    }
    amf +=
        "</mesh></object><constellation id=\"1\"><instance objectid=\"0\"><deltax>10</deltax>"
        "<rz>3.14159265358979323846</rz></instance><instance objectid=\"0\"><scale>2</scale>"
        "</instance></constellation></amf>";
    for (bool zipped : {false, true}) {
        Model m = parse_amf(zipped ? make_zip({{"x.amf", amf}}) : amf, "a.amf");
        ASSERT_EQ(m.volumes.size(), 4u);  // 2 volumes x 2 instances
        EXPECT_EQ(m.volumes[0].extruder, 4);
        EXPECT_EQ(m.volumes[1].extruder, 2);  // the object's
        EXPECT_EQ(m.volumes[0].name, "obj");
        EXPECT_EQ(m.volumes[2].object, 1);
        Mesh whole = m.volumes[0].mesh, doubled = m.volumes[2].mesh;
        whole.append(m.volumes[1].mesh);
        doubled.append(m.volumes[3].mesh);
        EXPECT_NEAR(whole.volume(), 1.0 / 6, 1e-12);  // rotation keeps volume
        EXPECT_NEAR(doubled.volume(), 8.0 / 6, 1e-12);
        EXPECT_NEAR(whole.bounds().min.x, 9.0, 1e-12);  // rotated half a turn, moved +10
    }
    EXPECT_NE(error_of(amf.substr(0, amf.find("</vertices>")), true).find("truncated XML"),
              std::string::npos);
    std::string bad = amf;
    bad.replace(bad.find("<v3>3</v3>"), 10, "<v3>9</v3>");
    EXPECT_NE(error_of(bad, true).find("out of range"), std::string::npos);
}

TEST(XmlLite, TokensEntitiesAndRefusals) {
    XmlReader x("<?xml version=\"1.0\"?><a k='&lt;&#65;&#x42;&amp;'><b/>t&gt;<![CDATA[<raw>]]></a>",
                "x.xml");
    ASSERT_EQ(x.next(), XmlReader::Token::Start);
    EXPECT_EQ(*x.attribute("k"), "<AB&");
    EXPECT_EQ(x.attribute("z"), nullptr);
    EXPECT_EQ(x.next(), XmlReader::Token::Start);
    EXPECT_EQ(x.name(), "b");
    EXPECT_EQ(x.next(), XmlReader::Token::End);
    EXPECT_EQ(x.next(), XmlReader::Token::Text);
    EXPECT_EQ(x.text(), "t>");
    EXPECT_EQ(x.next(), XmlReader::Token::Text);
    EXPECT_EQ(x.text(), "<raw>");
    EXPECT_EQ(x.next(), XmlReader::Token::End);
    EXPECT_EQ(x.next(), XmlReader::Token::Eof);
    auto fails = [](const std::string& text, const std::string& part) {
        XmlReader r(text, "x.xml");
        try {
            while (r.next() != XmlReader::Token::Eof) {
            }
        } catch (const InputError& e) {
            return std::string(e.what()).find(part) != std::string::npos;
        }
        return false;
    };
    EXPECT_TRUE(fails("<!DOCTYPE a [<!ENTITY e \"x\">]><a>&e;</a>", "DTDs"));
    EXPECT_TRUE(fails("<a>&e;</a>", "unknown entity"));
    EXPECT_TRUE(fails("<a><b></a>", "does not match"));
    EXPECT_TRUE(fails("<a x=\"1\" x=\"2\"/>", "twice"));
    EXPECT_TRUE(fails("<a></a><b/>", "more than one root"));
    EXPECT_TRUE(fails("<a>\n<b>", "line 2: truncated XML"));
    EXPECT_TRUE(fails("", "no XML element"));
    EXPECT_TRUE(fails("<a>&#0;</a>", "bad character reference"));
    std::string deep;
    for (int k = 0; k < 300; ++k) deep += "<d>";
    EXPECT_TRUE(fails(deep, "nested too deeply"));
}

// Files PrusaSlicer 2.5.0 wrote from our 3MF (tests/core/data/README.md): both formats give the
// two volumes back with their extruders, triangles and place.
TEST(PrusaSlicerFiles, DualCylinder3mfAndZippedAmf) {
    const std::string dir = std::string(FABSYNTH_SOURCE_DIR) + "/tests/core/data/";
    Model source_a = read_model(std::string(FABSYNTH_SHARED_DATA) + "/meshes/dual/dual_cyl_a.stl");
    Model source_b = read_model(std::string(FABSYNTH_SHARED_DATA) + "/meshes/dual/dual_cyl_b.stl");
    for (const char* file : {"prusaslicer_dual_cyl.3mf", "prusaslicer_dual_cyl.zip.amf"}) {
        Model m = read_model(dir + file);
        ASSERT_EQ(m.volumes.size(), 2u) << file;
        EXPECT_EQ(m.volumes[0].name, "dual_cyl_a");
        EXPECT_EQ(m.volumes[1].name, "dual_cyl_b");
        EXPECT_EQ(m.volumes[0].extruder, 1);
        EXPECT_EQ(m.volumes[1].extruder, 2);
        EXPECT_EQ(m.volumes[1].object, 0);
        EXPECT_EQ(m.volumes[0].mesh.triangles.size(), 220u);
        EXPECT_EQ(m.volumes[1].mesh.triangles.size(), 220u);
        EXPECT_NEAR(m.volumes[0].mesh.volume(), source_a.volumes[0].mesh.volume(), 1e-3);
        EXPECT_NEAR(m.volumes[1].mesh.volume(), source_b.volumes[0].mesh.volume(), 1e-3);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(m.volumes[0].mesh.bounds().min[k], source_a.bounds().min[k], 1e-5) << file;
            EXPECT_NEAR(m.volumes[1].mesh.bounds().max[k], source_b.bounds().max[k], 1e-5) << file;
        }
    }
}

// PrusaSlicer modifiers (and support blockers/enforcers, negative volumes) shape settings, not
// the print: like its `--info` (ModelObject::raw_mesh), we leave them out.
TEST(PrusaSlicerFiles, ModifierVolumesAreNotPrinted) {
    Model m;
    Mesh tet;
    tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    m.volumes.push_back({"part", 1, tet});
    m.volumes.push_back({"modifier", 2, tet});
    std::string bytes = make_3mf(m);
    ZipReader zip(bytes, "m.3mf");
    std::vector<ZipFile> files;
    for (const ZipEntry& e : zip.entries()) files.push_back({e.name, zip.read(e)});
    std::string& config = files.back().data;
    ASSERT_EQ(files.back().name, "Metadata/Slic3r_PE_model.config");
    size_t second = config.find("ModelPart", config.find("lastid=\"7\""));
    config.replace(second, 9, "ParameterModifier");
    Model r = parse_3mf(make_zip(files), "m.3mf");
    ASSERT_EQ(r.volumes.size(), 1u);
    EXPECT_EQ(r.volumes[0].name, "part");

    std::string amf = "<amf><object id=\"0\"><mesh><vertices>";
    for (const Vec3& p : tet.vertices)
        amf += "<vertex><coordinates><x>" + std::to_string(p.x) + "</x><y>" + std::to_string(p.y) +
               "</y><z>" + std::to_string(p.z) + "</z></coordinates></vertex>";
    amf += "</vertices>";
    for (const char* type : {"ModelPart", "SupportBlocker"}) {
        amf += std::string("<volume><metadata type=\"slic3r.volume_type\">") + type + "</metadata>";
        for (const auto& t : tet.triangles)
            amf += "<triangle><v1>" + std::to_string(t[0]) + "</v1><v2>" + std::to_string(t[1]) +
                   "</v2><v3>" + std::to_string(t[2]) + "</v3></triangle>";
        amf += "</volume>";
    }
    amf += "</mesh></object></amf>";
    EXPECT_EQ(parse_amf(amf, "m.amf").volumes.size(), 1u);
}
