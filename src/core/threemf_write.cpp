// 3MF writing: one <object> per Volume::object group with all its volumes' triangles, one build
// item each, and Metadata/Slic3r_PE_model.config naming each volume's triangle range and
// extruder, as PrusaSlicer writes and reads them. Numbers use the shortest text that reads back
// to the same double, so our reader returns identical geometry.
#include <charconv>
#include <map>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/zip_writer.h"

namespace fab {

namespace {

void put_number(std::string& out, double v) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, end);
}

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') out += c;
        }
    }
    return out;
}

const char* kContentTypes =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">\n"
    " <Default Extension=\"rels\" "
    "ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>\n"
    " <Default Extension=\"model\" "
    "ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>\n"
    " <Default Extension=\"config\" ContentType=\"text/xml\"/>\n"
    "</Types>\n";

const char* kRels =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">\n"
    " <Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
    "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>\n"
    "</Relationships>\n";

}  // namespace

std::string make_3mf(const Model& model) {
    std::map<int, std::vector<const Volume*>> groups;
    for (const Volume& v : model.volumes)
        if (!v.mesh.triangles.empty()) groups[v.object].push_back(&v);
    std::string xml =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<model unit=\"millimeter\" xml:lang=\"en-US\" "
        "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\" "
        "xmlns:slic3rpe=\"http://schemas.slic3r.org/3mf/2017/06\">\n"
        " <metadata name=\"slic3rpe:Version3mf\">1</metadata>\n"
        " <metadata name=\"Application\">fabsynth</metadata>\n"
        " <resources>\n";
    std::string config = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<config>\n";
    std::string build = " <build>\n";
    int id = 0;
    for (const auto& [object, volumes] : groups) {
        const std::string name = escape(volumes.front()->name);
        xml +=
            "  <object id=\"" + std::to_string(++id) + "\" name=\"" + name + "\" type=\"model\">\n";
        xml += "   <mesh>\n    <vertices>\n";
        for (const Volume* v : volumes) {
            for (const Vec3& p : v->mesh.vertices) {
                xml += "     <vertex x=\"";
                put_number(xml, p.x);
                xml += "\" y=\"";
                put_number(xml, p.y);
                xml += "\" z=\"";
                put_number(xml, p.z);
                xml += "\"/>\n";
            }
        }
        xml += "    </vertices>\n    <triangles>\n";
        config += " <object id=\"" + std::to_string(id) + "\" instances_count=\"1\">\n";
        config += "  <metadata type=\"object\" key=\"name\" value=\"" + name + "\"/>\n";
        long base = 0, first = 0;
        for (const Volume* v : volumes) {
            for (const auto& t : v->mesh.triangles)
                xml += "     <triangle v1=\"" + std::to_string(base + t[0]) + "\" v2=\"" +
                       std::to_string(base + t[1]) + "\" v3=\"" + std::to_string(base + t[2]) +
                       "\"/>\n";
            long last = first + long(v->mesh.triangles.size()) - 1;
            config += "  <volume firstid=\"" + std::to_string(first) + "\" lastid=\"" +
                      std::to_string(last) + "\">\n";
            config +=
                "   <metadata type=\"volume\" key=\"name\" value=\"" + escape(v->name) + "\"/>\n";
            config += "   <metadata type=\"volume\" key=\"volume_type\" value=\"ModelPart\"/>\n";
            config += "   <metadata type=\"volume\" key=\"extruder\" value=\"" +
                      std::to_string(v->extruder) + "\"/>\n";
            config += "  </volume>\n";
            base += long(v->mesh.vertices.size());
            first = last + 1;
        }
        xml += "    </triangles>\n   </mesh>\n  </object>\n";
        config += " </object>\n";
        build += "  <item objectid=\"" + std::to_string(id) + "\" printable=\"1\"/>\n";
    }
    xml += " </resources>\n" + build + " </build>\n</model>\n";
    config += "</config>\n";
    return make_zip({{"[Content_Types].xml", kContentTypes},
                     {"_rels/.rels", kRels},
                     {"3D/3dmodel.model", xml},
                     {"Metadata/Slic3r_PE_model.config", config}});
}

void write_3mf(const std::string& path, const Model& model) {
    write_file_atomic(path, make_3mf(model));
}

}  // namespace fab
