// Helpers shared by the slicer tests: box meshes, temporary directories, running the CLI.
#pragma once
#include <filesystem>
#include <string>

#include "core/mesh.h"
#include "support/cli.h"

namespace fab::slicer::test {

using fab::test::fresh_temp_dir;
using fab::test::run_fabsynth;
using fab::test::slurp;

inline Mesh box_mesh(Vec3 a, Vec3 b) {
    Mesh m;
    m.vertices = {{a.x, a.y, a.z}, {b.x, a.y, a.z}, {b.x, b.y, a.z}, {a.x, b.y, a.z},
                  {a.x, a.y, b.z}, {b.x, a.y, b.z}, {b.x, b.y, b.z}, {a.x, b.y, b.z}};
    m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                   {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    return m;
}

inline Model model_of(Mesh m, int extruder = 1) {
    Model model;
    model.volumes.push_back({"box", extruder, 0, std::move(m)});
    return model;
}

inline std::filesystem::path temp_dir(const std::string& name) {
    return fresh_temp_dir("slicer_" + name);
}

// Runs `fabsynth ARGS` quietly; returns the exit code.
inline int run_cli(const std::string& args) {
    return run_fabsynth(args).code;
}

}  // namespace fab::slicer::test
