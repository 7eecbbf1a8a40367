// Indexed triangle meshes and models made of volumes (one per material/extruder).
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/vec.h"

namespace fab {

struct Bounds3 {
    Vec3 min{1e300, 1e300, 1e300}, max{-1e300, -1e300, -1e300};
    bool empty() const { return min.x > max.x; }
    void add(Vec3 p);
    Vec3 size() const { return empty() ? Vec3{} : max - min; }
    Vec3 center() const { return (min + max) * 0.5; }
};

struct Mesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;

    Bounds3 bounds() const;
    double volume() const;  // signed, from the divergence theorem (positive when outward-facing)
    double surface_area() const;
    void transform(const std::array<double, 12>& m);  // row-major 3x4 affine
    void translate(Vec3 d);
    void rotate_z(double radians, Vec3 center);
    void append(const Mesh& other);
};

// A model: volumes of one object (PrusaSlicer "volumes"), each printed by one extruder.
struct Volume {
    std::string name;
    int extruder = 1;  // 1-based, like PrusaSlicer
    Mesh mesh;
    int object = 0;  // index of the object (3MF build item, AMF instance) it belongs to

    Volume() = default;
    Volume(std::string n, int e, Mesh m, int o = 0)
        : name(std::move(n)), extruder(e), mesh(std::move(m)), object(o) {}
    // {name, extruder, object, mesh}: the order callers used while `object` came before `mesh`.
    Volume(std::string n, int e, int o, Mesh m) : Volume(std::move(n), e, std::move(m), o) {}
};
struct Model {
    std::vector<Volume> volumes;
    Bounds3 bounds() const;
};

struct MeshCheck {
    long open_edges = 0;          // edges used by one triangle
    long non_manifold_edges = 0;  // edges used by more than two triangles
    long degenerate_triangles = 0;
    long duplicate_triangles = 0;
    long parts = 0;   // shells: triangles joined across edges used exactly twice (admesh's parts)
    long pieces = 0;  // shells enclosing material (positive signed volume): a sealed cavity is a
                      // shell, not a piece
    bool watertight() const { return open_edges == 0 && non_manifold_edges == 0; }
};

// Merges vertices closer than `epsilon` mm (exact duplicates with 0) and drops triangles that
// become degenerate. Returns the number of vertices removed.
long merge_vertices(Mesh& m, double epsilon = 0.0);
MeshCheck check_mesh(const Mesh& m);

}  // namespace fab
