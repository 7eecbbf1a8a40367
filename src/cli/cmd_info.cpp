// `fabsynth info MESH...`: model information in PrusaSlicer's `--info` layout.
#include <cstdio>
#include <filesystem>
#include <map>

#include "cli/commands.h"
#include "core/error.h"
#include "core/mesh_io.h"

namespace fab::cli {

namespace {

void print_object(const std::string& path, const std::vector<const Volume*>& volumes) {
    Bounds3 b;
    long facets = 0, open = 0, nonmanifold = 0, parts = 0;
    double volume = 0;
    for (const Volume* v : volumes) {
        for (const Vec3& p : v->mesh.vertices) b.add(p);
        facets += long(v->mesh.triangles.size());
        MeshCheck c = check_mesh(v->mesh);
        open += c.open_edges;
        nonmanifold += c.non_manifold_edges;
        parts += c.parts;
        volume += v->mesh.volume();
    }
    Vec3 s = b.size();
    std::printf("[%s]\n", std::filesystem::path(path).filename().string().c_str());
    std::printf("size_x = %f\nsize_y = %f\nsize_z = %f\n", s.x, s.y, s.z);
    std::printf("min_x = %f\nmin_y = %f\nmin_z = %f\n", b.min.x, b.min.y, b.min.z);
    std::printf("max_x = %f\nmax_y = %f\nmax_z = %f\n", b.max.x, b.max.y, b.max.z);
    std::printf("number_of_facets = %ld\n", facets);
    std::printf("manifold = %s\n", open == 0 && nonmanifold == 0 ? "yes" : "no");
    if (open) std::printf("open_edges = %ld\n", open);
    if (nonmanifold) std::printf("non_manifold_edges = %ld\n", nonmanifold);
    std::printf("number_of_parts = %ld\n", parts);
    if (volumes.size() > 1) std::printf("number_of_volumes = %zu\n", volumes.size());
    std::printf("volume = %f\n", volume);
}

}  // namespace

int run_info(const Args& args) {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        std::printf(
            "usage: fabsynth info MESH...\n"
            "Prints size, bounds, facet count, manifoldness, parts (shells) and volume of each\n"
            "object of each mesh file (STL, OBJ, 3MF, AMF), in the layout of `prusa-slicer "
            "--info`;\n"
            "3MF build-item and AMF instance transforms are applied.\n");
        return args.empty() ? 2 : 0;
    }
    for (const std::string& path : args)
        if (!path.empty() && path[0] == '-') throw InputError("", "unknown option '" + path + "'");
    for (const std::string& path : args) {
        Model model = read_model(path);
        std::map<int, std::vector<const Volume*>>
            objects;  // one block per object, like PrusaSlicer
        for (const Volume& v : model.volumes) objects[v.object].push_back(&v);
        for (const auto& [index, volumes] : objects) print_object(path, volumes);
    }
    return 0;
}

}  // namespace fab::cli
