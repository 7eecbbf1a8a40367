// End to end through the built binary: `fabsynth info` output and its error line / exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include "test_util.h"

namespace {

struct CliRun {
    int status;
    std::string output;  // stdout and stderr
};

CliRun run(const std::string& args) {
    EXPECT_TRUE(std::filesystem::exists(FABSYNTH_BINARY)) << "build the fabsynth target first";
    std::string cmd = std::string("'") + FABSYNTH_BINARY + "' " + args + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    CliRun r{-1, {}};
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int st = ::pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

}  // namespace

TEST(CliInfo, MissingFileIsOneErrorLineExit2) {
    CliRun r = run("info /nonexistent.stl");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.output, "fabsynth: error: /nonexistent.stl: no such file\n");
}

TEST(CliInfo, TruncatedStlIsOneErrorLineExit2) {
    fab::test::ScratchDir dir;
    std::string stl(80, ' ');
    stl += std::string("\x0a\0\0\0", 4) + std::string(120, '\0');  // declares 10 triangles, holds 2
    std::string path = dir.write("cut.stl", stl);
    CliRun r = run("info '" + path + "'");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.output,
              "fabsynth: error: " + path +
                  ": truncated binary STL: header declares 10 triangles but the file holds 2\n");
}

TEST(CliInfo, PrusaSlicerLayoutPerObject) {
    CliRun r = run(std::string("info '") + FABSYNTH_SHARED_DATA + "/meshes/prusa_20mm_cube.obj'");
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.output,
              "[prusa_20mm_cube.obj]\nsize_x = 20.000000\nsize_y = 20.000000\nsize_z = 20.000000\n"
              "min_x = 0.000000\nmin_y = 0.000000\nmin_z = 0.000000\nmax_x = 20.000000\n"
              "max_y = 20.000000\nmax_z = 20.000000\nnumber_of_facets = 12\nmanifold = yes\n"
              "number_of_parts = 1\nvolume = 8000.000000\n");
    CliRun g = run(std::string("info '") + FABSYNTH_SHARED_DATA + "/meshes/3mfc_cube_gears.3mf'");
    EXPECT_EQ(g.status, 0);
    size_t blocks = 0;
    for (size_t at = 0; (at = g.output.find("[3mfc_cube_gears.3mf]", at)) != std::string::npos;
         ++at)
        ++blocks;
    EXPECT_EQ(blocks, 17u);
    CliRun two =
        run(std::string("info '") + FABSYNTH_SHARED_DATA + "/meshes/prusa_two_hollow_squares.obj'");
    EXPECT_NE(two.output.find("number_of_parts = 2\n"), std::string::npos);  // as PrusaSlicer
}

TEST(CliInfo, CorruptArchiveIsOneErrorLineExit2) {
    fab::test::ScratchDir dir;
    std::string path = dir.write("bad.3mf", std::string("PK\x03\x04", 4) + std::string(100, 'x'));
    CliRun r = run("info '" + path + "'");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.output,
              "fabsynth: error: " + path + ": not a ZIP archive (no end of central directory)\n");
}
