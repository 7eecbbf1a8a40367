// AMF reading (ISO/ASTM 52915: <object><mesh><vertices>, one <volume> of triangles per
// material), plain or zipped, with Slic3r/PrusaSlicer's `slic3r.extruder` metadata per volume or
// object and <constellation> instances (deltax/y/z, rx/ry/rz in radians as PrusaSlicer writes
// them, scale or scalex/y/z, mirrorx/y/z).
#include <cmath>
#include <map>

#include "core/affine.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh_io.h"
#include "core/xml_lite.h"
#include "core/zip_reader.h"

namespace fab {

namespace {

using Token = XmlReader::Token;

struct AmfObject {
    std::string name;
    int extruder = 0;
    std::vector<Vec3> vertices;
    std::vector<Volume> volumes;
    std::vector<bool> model_part;  // per volume: false for modifiers and support blockers
};

struct Instance {
    std::string object_id;
    std::map<std::string, double> values;  // deltax, rz, scale, ...
};

Affine instance_transform(const Instance& in) {
    auto get = [&](const char* k, double fallback) {
        auto it = in.values.find(k);
        return it == in.values.end() ? fallback : it->second;
    };
    double s = get("scale", 1.0);
    Affine m = {get("scalex", s) * (get("mirrorx", 1) < 0 ? -1 : 1), 0, 0, 0, 0,
                get("scaley", s) * (get("mirrory", 1) < 0 ? -1 : 1), 0, 0, 0, 0,
                get("scalez", s) * (get("mirrorz", 1) < 0 ? -1 : 1), 0};
    double rx = get("rx", 0), ry = get("ry", 0), rz = get("rz", 0);
    Affine rot_x = {1, 0, 0, 0, 0, std::cos(rx), -std::sin(rx), 0, 0, std::sin(rx), std::cos(rx),
                    0};
    Affine rot_y = {std::cos(ry),  0, std::sin(ry), 0, 0, 1, 0, 0,
                    -std::sin(ry), 0, std::cos(ry), 0};
    Affine rot_z = {
        std::cos(rz), -std::sin(rz), 0, 0, std::sin(rz), std::cos(rz), 0, 0, 0, 0, 1, 0};
    m = compose(rot_z, compose(rot_y, compose(rot_x, m)));
    m[3] = get("deltax", 0);
    m[7] = get("deltay", 0);
    m[11] = get("deltaz", 0);
    return m;
}

struct AmfParser {
    AmfParser(std::string_view text, const std::string& name, const MeshReadLimits& limits)
        : xml(text, name), lim(limits) {}
    XmlReader xml;
    const MeshReadLimits& lim;
    std::map<std::string, AmfObject> objects;
    std::vector<std::string> order;  // object ids as they appear
    std::vector<Instance> instances;
    double unit = 1.0;
    AmfObject* object = nullptr;
    Volume* volume = nullptr;
    std::string path, meta_type;
    double xyz[3] = {0, 0, 0};
    long long tri[3] = {0, 0, 0};
    int seen = 0;  // bit mask of the x/y/z or v1/v2/v3 children read
    long long triangles = 0;

    double number(const std::string& text) {
        double d;
        if (!parse_double(text, d)) xml.fail("'" + text.substr(0, 40) + "' is not a finite number");
        return d;
    }

    void start() {
        std::string_view el = xml.name();
        if (xml.depth() == 1) {
            if (el != "amf") xml.fail("root element is <" + std::string(el) + ">, expected <amf>");
            const std::string* u = xml.attribute("unit");
            static const std::map<std::string, double> units = {
                {"millimeter", 1.0}, {"micron", 0.001}, {"centimeter", 10.0},
                {"meter", 1000.0},   {"inch", 25.4},    {"feet", 304.8}};
            if (u && !units.count(*u)) xml.fail("unknown unit '" + *u + "'");
            if (u) unit = units.at(*u);
            return;
        }
        if (!path.empty()) path += '/';
        path += el;
        if (path == "object") {
            const std::string* id = xml.attribute("id");
            std::string key = id ? *id : std::to_string(order.size());
            if (objects.count(key)) xml.fail("object id " + key + " given twice");
            order.push_back(key);
            object = &objects[key];
        } else if (path == "object/mesh/volume") {
            object->volumes.emplace_back();
            volume = &object->volumes.back();
            object->model_part.push_back(true);
            volume->extruder = 0;  // until metadata says otherwise: the object's
        } else if (path == "object/mesh/vertices/vertex" || path == "object/mesh/volume/triangle") {
            seen = 0;
        } else if (el == "metadata") {
            const std::string* t = xml.attribute("type");
            meta_type = t ? *t : std::string();
        } else if (path == "constellation/instance") {
            const std::string* id = xml.attribute("objectid");
            if (!id) xml.fail("<instance> without objectid");
            instances.push_back({*id, {}});
        }
    }

    void text() {
        const std::string& t = xml.text();
        std::string_view leaf = std::string_view(path).substr(path.rfind('/') + 1);
        if (path.starts_with("object/mesh/vertices/vertex/coordinates/") && leaf.size() == 1 &&
            leaf[0] >= 'x' && leaf[0] <= 'z') {
            xyz[leaf[0] - 'x'] = number(t);
            seen |= 1 << (leaf[0] - 'x');
        } else if (path.starts_with("object/mesh/volume/triangle/") && leaf.size() == 2 &&
                   leaf[0] == 'v' && leaf[1] >= '1' && leaf[1] <= '3') {
            if (!parse_int(t, tri[leaf[1] - '1']))
                xml.fail("triangle index '" + t.substr(0, 40) + "' is not an integer");
            seen |= 1 << (leaf[1] - '1');
        } else if (leaf == "metadata" &&
                   (path == "object/metadata" || path == "object/mesh/volume/metadata")) {
            Volume* v = path == "object/metadata" ? nullptr : volume;
            if (meta_type == "name") (v ? v->name : object->name) = t;
            if (meta_type == "slic3r.extruder") {
                long long e;
                if (!parse_int(t, e) || e < 0 || e > 255)
                    xml.fail("slic3r.extruder '" + t.substr(0, 40) + "' is not 0-255");
                (v ? v->extruder : object->extruder) = int(e);
            }
            if (v && ((meta_type == "slic3r.volume_type" && t != "ModelPart") ||
                      (meta_type == "slic3r.modifier" && t == "1")))
                object->model_part.back() = false;
        } else if (path.starts_with("constellation/instance/")) {
            instances.back().values[std::string(leaf)] = number(t);
        }
    }

    void end() {
        if (path == "object/mesh/vertices/vertex") {
            if (seen != 7) xml.fail("vertex without x, y and z coordinates");
            if ((long long)object->vertices.size() >= 3 * lim.max_triangles)
                xml.fail("too many vertices");
            object->vertices.push_back({xyz[0], xyz[1], xyz[2]});
        } else if (path == "object/mesh/volume/triangle") {
            if (seen != 7) xml.fail("triangle without v1, v2 and v3");
            for (long long i : tri)
                if (i < 0 || i >= (long long)object->vertices.size())
                    xml.fail("triangle vertex index " + std::to_string(i) + " out of range");
            if (++triangles > lim.max_triangles) xml.fail("too many triangles");
            volume->mesh.triangles.push_back({int(tri[0]), int(tri[1]), int(tri[2])});
        } else if (path == "object/mesh/volume") {
            volume = nullptr;
        } else if (path == "object") {
            object = nullptr;
        }
        size_t slash = path.rfind('/');
        path.resize(slash == std::string::npos ? 0 : slash);
    }
};

// Gives each volume its own compact vertex array and the object's extruder when it has none.
void finish_object(AmfObject& o) {
    for (Volume& v : o.volumes) {
        std::vector<int> remap(o.vertices.size(), -1);
        for (auto& t : v.mesh.triangles) {
            for (int& i : t) {
                if (remap[i] < 0) {
                    remap[i] = int(v.mesh.vertices.size());
                    v.mesh.vertices.push_back(o.vertices[i]);
                }
                i = remap[i];
            }
        }
        if (v.name.empty()) v.name = o.name;
        if (v.extruder <= 0) v.extruder = o.extruder > 0 ? o.extruder : 1;
    }
}

std::string unzip_amf(const std::string& bytes, const std::string& name,
                      const MeshReadLimits& lim) {
    ZipReader zip(bytes, name, lim);
    const ZipEntry* pick = nullptr;
    for (const ZipEntry& e : zip.entries()) {
        bool amf = e.name.size() > 4 && e.name.compare(e.name.size() - 4, 4, ".amf") == 0;
        if (amf || (zip.entries().size() == 1 && e.name.back() != '/')) pick = &e;
        if (amf) break;
    }
    if (!pick) throw InputError(name, "zipped AMF holds no .amf entry");
    return zip.read(*pick);
}

}  // namespace

Model parse_amf(const std::string& bytes, const std::string& name, const MeshReadLimits& lim) {
    if (bytes.empty()) throw InputError(name, "empty file");
    std::string unzipped = looks_like_zip(bytes) ? unzip_amf(bytes, name, lim) : std::string();
    std::string_view text = unzipped.empty() ? std::string_view(bytes) : std::string_view(unzipped);
    AmfParser p(text, name, lim);
    for (Token t = p.xml.next(); t != Token::Eof; t = p.xml.next()) {
        if (t == Token::Start)
            p.start();
        else if (t == Token::Text)
            p.text();
        else if (t == Token::End && p.xml.depth() >= 1)
            p.end();
    }
    for (auto& [id, o] : p.objects) finish_object(o);
    if (p.instances.empty())
        for (const std::string& id : p.order) p.instances.push_back({id, {}});
    Model model;
    long long triangles = 0;
    for (size_t k = 0; k < p.instances.size(); ++k) {
        auto it = p.objects.find(p.instances[k].object_id);
        if (it == p.objects.end())
            throw InputError(name, "instance of missing object " + p.instances[k].object_id);
        Affine m = compose(affine_scale(p.unit), instance_transform(p.instances[k]));
        const AmfObject& o = it->second;
        for (size_t vi = 0; vi < o.volumes.size(); ++vi) {
            const Volume& src = o.volumes[vi];
            if (src.mesh.triangles.empty() || !o.model_part[vi]) continue;
            triangles += (long long)src.mesh.triangles.size();
            if (triangles > lim.max_triangles)
                throw InputError(name, "too many triangles after placing instances");
            Volume v = src;
            v.object = int(k);
            apply_affine(v.mesh, m);
            model.volumes.push_back(std::move(v));
        }
    }
    if (model.volumes.empty()) throw InputError(name, "AMF holds no triangles");
    return model;
}

Model read_amf(const std::string& path, const MeshReadLimits& lim) {
    return parse_amf(read_file(path), path, lim);
}

}  // namespace fab
