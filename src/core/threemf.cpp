// 3MF reading (3MF Core Specification 1.3: objects, meshes, components, build items with
// transforms, model units) and PrusaSlicer's per-volume extruders from
// Metadata/Slic3r_PE_model.config. Meshes stay indexed as the file gives them (no merging, so
// facet counts match PrusaSlicer's). Nothing a file carries is ever run.
#include <algorithm>
#include <map>
#include <set>

#include "core/affine.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh_io.h"
#include "core/xml_lite.h"
#include "core/zip_reader.h"

namespace fab {

namespace {

using Token = XmlReader::Token;

struct Component {
    long long object_id;
    Affine transform;
};

struct Object3mf {
    std::string name;
    Mesh mesh;
    std::vector<Component> components;
};

// Slic3r_PE_model.config: one object's volumes as triangle ranges.
struct VolumeRange {
    long long first = 0, last = -1;
    int extruder = 0;  // 0: the object's
    std::string name;
    bool model_part = true;  // false for modifiers, support blockers/enforcers, negative volumes
};
struct ObjectConfig {
    int extruder = 0;
    std::vector<VolumeRange> volumes;
};

struct Build {
    long long object_id;
    Affine transform;
};

struct Parsed {
    std::map<long long, Object3mf> objects;
    std::vector<Build> build;
    double unit = 1.0;  // mm per model unit
};

double unit_to_mm(const std::string& unit, XmlReader& xml) {
    static const std::map<std::string, double> units = {{"micron", 0.001},    {"millimeter", 1.0},
                                                        {"centimeter", 10.0}, {"inch", 25.4},
                                                        {"foot", 304.8},      {"meter", 1000.0}};
    auto it = units.find(unit);
    if (it == units.end()) xml.fail("unknown unit '" + unit + "'");
    return it->second;
}

const std::string& required(XmlReader& xml, const char* key) {
    const std::string* v = xml.attribute(key);
    if (!v) xml.fail("<" + std::string(xml.name()) + "> without attribute " + key);
    return *v;
}

double number_attr(XmlReader& xml, const char* key) {
    double d;
    if (!parse_double(required(xml, key), d))
        xml.fail(std::string("attribute ") + key + " is not a finite number");
    return d;
}

long long int_attr(XmlReader& xml, const char* key) {
    long long i;
    if (!parse_int(required(xml, key), i))
        xml.fail(std::string("attribute ") + key + " is not an integer");
    return i;
}

// "m00 m01 m02 m10 m11 m12 m20 m21 m22 m30 m31 m32" (row vectors: p' = p M) to our 3x4 layout.
Affine transform_attr(XmlReader& xml) {
    const std::string* s = xml.attribute("transform");
    if (!s) return affine_identity();
    double v[12];
    size_t at = 0;
    for (double& x : v) {
        while (at < s->size() && std::isspace(static_cast<unsigned char>((*s)[at]))) ++at;
        size_t end = at;
        while (end < s->size() && !std::isspace(static_cast<unsigned char>((*s)[end]))) ++end;
        if (!parse_double(std::string_view(*s).substr(at, end - at), x))
            xml.fail("transform needs 12 finite numbers");
        at = end;
    }
    if (s->find_first_not_of(" \t\r\n", at) != std::string::npos)
        xml.fail("transform needs 12 numbers");
    return {v[0], v[3], v[6], v[9], v[1], v[4], v[7], v[10], v[2], v[5], v[8], v[11]};
}

Parsed parse_model_xml(std::string_view text, const std::string& name, const MeshReadLimits& lim) {
    XmlReader xml(text, name);
    Parsed p;
    Object3mf* object = nullptr;
    std::string path;  // element path below <model>, e.g. "resources/object/mesh/vertices"
    long long triangles = 0;
    bool seen_model = false;
    for (Token t = xml.next(); t != Token::Eof; t = xml.next()) {
        if (t == Token::End) {
            if (path == "resources/object") object = nullptr;
            size_t slash = path.rfind('/');
            if (xml.depth() >= 1) path.resize(slash == std::string::npos ? 0 : slash);
            continue;
        }
        if (t != Token::Start) continue;
        std::string_view el = xml.name();
        if (xml.depth() == 1) {
            if (el != "model")
                xml.fail("root element is <" + std::string(el) + ">, expected <model>");
            seen_model = true;
            if (const std::string* u = xml.attribute("unit")) p.unit = unit_to_mm(*u, xml);
            continue;
        }
        if (!path.empty()) path += '/';
        path += el;
        if (path == "resources/object") {
            long long id = int_attr(xml, "id");
            auto [it, fresh] = p.objects.try_emplace(id);
            if (!fresh) xml.fail("object id " + std::to_string(id) + " given twice");
            object = &it->second;
            if (const std::string* n = xml.attribute("name")) object->name = *n;
        } else if (path == "resources/object/mesh/vertices/vertex") {
            if ((long long)object->mesh.vertices.size() >= 3 * lim.max_triangles)
                xml.fail("too many vertices");
            object->mesh.vertices.push_back(
                {number_attr(xml, "x"), number_attr(xml, "y"), number_attr(xml, "z")});
        } else if (path == "resources/object/mesh/triangles/triangle") {
            std::array<int, 3> tri;
            const char* keys[3] = {"v1", "v2", "v3"};
            for (int k = 0; k < 3; ++k) {
                long long v = int_attr(xml, keys[k]);
                if (v < 0 || v >= (long long)object->mesh.vertices.size())
                    xml.fail("triangle vertex index " + std::to_string(v) + " out of range");
                tri[k] = int(v);
            }
            if (++triangles > lim.max_triangles) xml.fail("too many triangles");
            object->mesh.triangles.push_back(tri);
        } else if (path == "resources/object/components/component") {
            object->components.push_back({int_attr(xml, "objectid"), transform_attr(xml)});
        } else if (path == "build/item") {
            p.build.push_back({int_attr(xml, "objectid"), transform_attr(xml)});
        }
    }
    if (!seen_model) xml.fail("no <model> element");
    return p;
}

std::map<long long, ObjectConfig> parse_prusa_config(std::string_view text,
                                                     const std::string& name) {
    XmlReader xml(text, name);
    std::map<long long, ObjectConfig> out;
    ObjectConfig* object = nullptr;
    VolumeRange* volume = nullptr;
    for (Token t = xml.next(); t != Token::Eof; t = xml.next()) {
        if (t == Token::End) {
            if (xml.name() == "volume") volume = nullptr;
            if (xml.name() == "object") object = nullptr;
            continue;
        }
        if (t != Token::Start) continue;
        if (xml.name() == "object" && xml.depth() == 2) {
            object = &out[int_attr(xml, "id")];
        } else if (xml.name() == "volume" && object) {
            object->volumes.push_back(
                {int_attr(xml, "firstid"), int_attr(xml, "lastid"), 0, {}, true});
            volume = &object->volumes.back();
        } else if (xml.name() == "metadata" && object) {
            const std::string* key = xml.attribute("key");
            const std::string* value = xml.attribute("value");
            if (!key || !value) continue;
            long long e = 0;
            if (*key == "extruder" && (!parse_int(*value, e) || e < 0 || e > 255))
                xml.fail("extruder '" + *value + "' is not a number from 0 to 255");
            if (*key == "extruder") (volume ? volume->extruder : object->extruder) = int(e);
            if (*key == "name" && volume) volume->name = *value;
            if (volume && ((*key == "volume_type" && *value != "ModelPart") ||
                           (*key == "modifier" && *value == "1")))
                volume->model_part = false;
        }
    }
    return out;
}

// The root model part named by _rels/.rels (falls back to the usual name).
std::string root_model_path(ZipReader& zip, const std::string& name) {
    const ZipEntry* rels = zip.find("_rels/.rels");
    if (!rels) return "3D/3dmodel.model";
    std::string text = zip.read(*rels);
    XmlReader xml(text, name + ":_rels/.rels");
    for (Token t = xml.next(); t != Token::Eof; t = xml.next()) {
        if (t != Token::Start || xml.name() != "Relationship") continue;
        const std::string* type = xml.attribute("Type");
        const std::string* target = xml.attribute("Target");
        if (type && target && type->size() >= 8 &&
            type->compare(type->size() - 8, 8, "/3dmodel") == 0)
            return *target;
    }
    return "3D/3dmodel.model";
}

// Triangles first..last of m with the vertices they use, in their original order.
Mesh sub_mesh(const Mesh& m, long long first, long long last) {
    std::vector<int> remap(m.vertices.size(), -1);
    for (long long k = first; k <= last; ++k)
        for (int i : m.triangles[size_t(k)]) remap[i] = 0;
    Mesh out;
    for (size_t i = 0; i < remap.size(); ++i) {
        if (remap[i] < 0) continue;
        remap[i] = int(out.vertices.size());
        out.vertices.push_back(m.vertices[i]);
    }
    for (long long k = first; k <= last; ++k) {
        auto t = m.triangles[size_t(k)];
        out.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
    }
    return out;
}

struct Flattener {
    const Parsed& parsed;
    const std::map<long long, ObjectConfig>& config;
    const std::string& name;
    const MeshReadLimits& lim;
    Model model;
    long long triangles = 0, placements = 0;
    std::set<long long> active;  // objects on the current component path (cycle check)
    // Components can reference each other exponentially often; real files place far fewer.
    static constexpr long long kMaxPlacements = 1'000'000;

    void add(long long id, const Affine& to_world, int object_index) {
        auto it = parsed.objects.find(id);
        if (it == parsed.objects.end())
            throw InputError(name, "reference to missing object " + std::to_string(id));
        if (!active.insert(id).second)
            throw InputError(name, "object " + std::to_string(id) + " contains itself");
        if (active.size() > 32) throw InputError(name, "components nested too deeply");
        if (++placements > kMaxPlacements)
            throw InputError(name,
                             "over " + std::to_string(kMaxPlacements) + " component placements");
        const Object3mf& o = it->second;
        triangles += (long long)o.mesh.triangles.size();
        if (triangles > lim.max_triangles)
            throw InputError(name, "too many triangles after placing components");
        if (!o.mesh.triangles.empty()) add_mesh(id, o, to_world, object_index);
        for (const Component& c : o.components)
            add(c.object_id, compose(to_world, c.transform), object_index);
        active.erase(id);
    }

    void add_mesh(long long id, const Object3mf& o, const Affine& to_world, int object_index) {
        auto cfg = config.find(id);
        std::vector<VolumeRange> ranges;
        int object_extruder = 0;
        if (cfg != config.end() && !cfg->second.volumes.empty()) {
            ranges = cfg->second.volumes;
            object_extruder = cfg->second.extruder;
        } else {
            if (cfg != config.end()) object_extruder = cfg->second.extruder;
            ranges.push_back({0, (long long)o.mesh.triangles.size() - 1, 0, {}, true});
        }
        for (const VolumeRange& r : ranges) {
            if (r.first < 0 || r.last < r.first || r.last >= (long long)o.mesh.triangles.size())
                throw InputError(name, "Slic3r_PE_model.config: volume triangles " +
                                           std::to_string(r.first) + "-" + std::to_string(r.last) +
                                           " outside object " + std::to_string(id));
            if (!r.model_part) continue;  // modifiers shape settings, not the print
            Volume v;
            v.name = !r.name.empty() ? r.name : o.name;
            v.extruder = r.extruder > 0 ? r.extruder : (object_extruder > 0 ? object_extruder : 1);
            v.object = object_index;
            v.mesh = sub_mesh(o.mesh, r.first, r.last);
            apply_affine(v.mesh, to_world);
            if (!v.mesh.triangles.empty()) model.volumes.push_back(std::move(v));
        }
    }
};

}  // namespace

Model parse_3mf(const std::string& bytes, const std::string& name, const MeshReadLimits& lim) {
    if (bytes.empty()) throw InputError(name, "empty file");
    if (!looks_like_zip(bytes)) throw InputError(name, "not a 3MF file (not a ZIP archive)");
    ZipReader zip(bytes, name, lim);
    std::string root = root_model_path(zip, name);
    const ZipEntry* model_entry = zip.find(root);
    if (!model_entry) throw InputError(name, "3MF archive has no model part '" + root + "'");
    std::string model_text = zip.read(*model_entry);
    Parsed parsed = parse_model_xml(model_text, name + ":" + model_entry->name, lim);
    std::map<long long, ObjectConfig> config;
    if (const ZipEntry* c = zip.find("Metadata/Slic3r_PE_model.config"))
        config = parse_prusa_config(zip.read(*c), name + ":" + c->name);
    if (parsed.build.empty()) throw InputError(name, "3MF model has no build items");
    Flattener f{parsed, config, name, lim, {}, 0, 0, {}};
    const Affine to_mm = affine_scale(parsed.unit);
    for (size_t k = 0; k < parsed.build.size(); ++k)
        f.add(parsed.build[k].object_id, compose(to_mm, parsed.build[k].transform), int(k));
    if (f.model.volumes.empty()) throw InputError(name, "3MF model holds no triangles");
    return std::move(f.model);
}

Model read_3mf(const std::string& path, const MeshReadLimits& lim) {
    return parse_3mf(read_file(path), path, lim);
}

}  // namespace fab
