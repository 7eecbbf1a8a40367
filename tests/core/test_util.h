// Shared helpers for the core tests: known meshes and a scratch directory per test.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/mesh.h"

namespace fab::test {

// An axis-aligned cube [0,s]^3 with 8 shared vertices and 12 outward-facing triangles.
inline Mesh cube(double s = 10.0, Vec3 at = {}) {
    Mesh m;
    for (int k = 0; k < 8; ++k)
        m.vertices.push_back(at + Vec3{(k & 1) * s, ((k >> 1) & 1) * s, ((k >> 2) & 1) * s});
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

// A fresh directory under the system temp dir, removed with the object.
struct ScratchDir {
    std::filesystem::path path;
    ScratchDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path = std::filesystem::temp_directory_path() /
               ("fabsynth_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
                std::to_string(::getpid()));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~ScratchDir() { std::filesystem::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
    std::string write(const std::string& name, const std::string& bytes) const {
        std::ofstream(path / name, std::ios::binary) << bytes;
        return file(name);
    }
};

}  // namespace fab::test
