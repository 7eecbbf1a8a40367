// atomic_file, json_io, merge_vertices/check_mesh and the progress bar.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/checked.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/mesh_io.h"
#include "core/outputs.h"
#include "core/polygon.h"
#include "core/progress.h"
#include "test_util.h"

using namespace fab;
using fab::test::cube;
using fab::test::ScratchDir;
namespace fs = std::filesystem;

namespace {
size_t files_in(const fs::path& dir) {
    return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST(AtomicFile, UncommittedWriteLeavesNothing) {
    ScratchDir dir;
    {
        AtomicFile f(dir.file("out.txt"));
        f.write("half");
        EXPECT_TRUE(fs::exists(f.temp_path()));
    }
    EXPECT_EQ(files_in(dir.path), 0u);
}

TEST(AtomicFile, FailedRenameLeavesNoTempAndKeepsTarget) {
    ScratchDir dir;
    fs::create_directories(dir.path / "target" /
                           "inside");  // a non-empty directory cannot be replaced
    EXPECT_THROW(write_file_atomic(dir.file("target"), "data"), InputError);
    EXPECT_EQ(files_in(dir.path), 1u);
    EXPECT_TRUE(fs::is_directory(dir.path / "target" / "inside"));
}

TEST(AtomicFile, CommitReplacesAndReadFileReadsBack) {
    ScratchDir dir;
    write_file_atomic(dir.file("a"), "old");
    write_file_atomic(dir.file("a"), std::string("new\0bytes", 9));
    EXPECT_EQ(read_file(dir.file("a")), std::string("new\0bytes", 9));
    EXPECT_EQ(files_in(dir.path), 1u);
    EXPECT_THROW(write_file_atomic(dir.file("no/such/dir/a"), "x"), InputError);
    try {
        read_file(dir.file("missing"));
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), dir.file("missing") + ": no such file");
    }
}

TEST(JsonIo, SyntaxErrorsNameFileAndByte) {
    try {
        parse_json("{\"a\": 1,\n \"b\": }", "s.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "s.json");
        EXPECT_EQ(std::string(e.what()), "JSON syntax error at byte 16");
    }
    try {
        parse_json("[1, 1e400]", "big.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), "big.json: JSON number overflow parsing '1e400'");
    }
    EXPECT_THROW(read_json_file("/nonexistent/x.json"), InputError);
}

TEST(JsonIo, TypedFieldsAndRoundTrip) {
    Json j = parse_json(R"({"a": 2.5, "b": "x", "o": {"c": 1}})", "t.json");
    EXPECT_EQ(get_number(j, "a", "", "t.json"), 2.5);
    EXPECT_EQ(get_number_or(j, "zz", 7.0, "", "t.json"), 7.0);
    try {
        get_number(j, "b", "", "t.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), "t.json: field 'b': expected a number");
    }
    try {
        get_number(j["o"], "d", "o", "t.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), "t.json: missing field 'o.d'");
    }
    ScratchDir dir;
    write_json_file(dir.file("r.json"), j);
    EXPECT_EQ(read_json_file(dir.file("r.json")), j);
}

TEST(MeshCheck, CubeWithMissingTriangleOrFace) {
    Mesh m = cube();
    m.triangles.erase(m.triangles.begin());  // one triangle of the bottom face
    MeshCheck c = check_mesh(m);
    EXPECT_EQ(c.open_edges, 3);              // its three edges are now used once
    m.triangles.erase(m.triangles.begin());  // the whole bottom face
    c = check_mesh(m);
    EXPECT_EQ(c.open_edges, 4);  // the square's border; the diagonal is gone
    EXPECT_EQ(c.non_manifold_edges, 0);
    EXPECT_FALSE(c.watertight());
}

TEST(MeshCheck, PartsDegenerateDuplicateAndNonManifold) {
    Mesh m = cube();
    m.append(cube(10, {20, 0, 0}));
    EXPECT_EQ(check_mesh(m).parts, 2);
    m.triangles.push_back(m.triangles[0]);  // a third use of three edges
    MeshCheck c = check_mesh(m);
    EXPECT_EQ(c.duplicate_triangles, 1);
    EXPECT_EQ(c.non_manifold_edges, 3);
    Mesh d = cube();
    d.vertices.push_back({5, 5, 5});
    d.triangles.push_back({0, 7, 8});  // collinear: zero area
    EXPECT_EQ(check_mesh(d).degenerate_triangles, 1);
}

TEST(MeshCheck, MergeVerticesOfTriangleSoup) {
    Mesh cube_mesh = cube(), soup;
    for (const auto& t : cube_mesh.triangles) {
        int base = int(soup.vertices.size());
        for (int i : t) soup.vertices.push_back(cube_mesh.vertices[i]);
        soup.triangles.push_back({base, base + 1, base + 2});
    }
    EXPECT_EQ(check_mesh(soup).open_edges, 36);
    EXPECT_EQ(merge_vertices(soup), 28);
    EXPECT_EQ(soup.vertices.size(), 8u);
    EXPECT_TRUE(check_mesh(soup).watertight());
    EXPECT_DOUBLE_EQ(soup.volume(), 1000.0);
    soup.vertices[0].x += 1e-4;  // merged only with a tolerance
    soup.vertices.push_back(cube_mesh.vertices[0]);
    soup.triangles.push_back({8, 1, 2});
    EXPECT_EQ(merge_vertices(soup, 1e-3), 1);
    EXPECT_EQ(soup.vertices.size(), 8u);
}

TEST(Progress, SilentWhenStderrIsNotATerminal) {
    int pipe_fd[2];
    ASSERT_EQ(::pipe(pipe_fd), 0);
    ::fcntl(pipe_fd[0], F_SETFL, O_NONBLOCK);
    int saved = ::dup(2);
    ::dup2(pipe_fd[1], 2);
    auto run = [](ProgressMode mode) {
        set_progress_mode(mode);
        Progress p("work", 10);
        p.advance(5);
        p.set_note("note");
        p.finish();
    };
    run(ProgressMode::Auto);  // stderr is the pipe: no bar
    char buf[4096];
    ssize_t quiet = ::read(pipe_fd[0], buf, sizeof buf);
    run(ProgressMode::Always);
    std::fflush(stderr);
    ssize_t forced = ::read(pipe_fd[0], buf, sizeof buf);
    ::dup2(saved, 2);
    ::close(saved);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    set_progress_mode(ProgressMode::Auto);
    EXPECT_LE(quiet, 0);
    ASSERT_GT(forced, 0);
    EXPECT_NE(std::string(buf, size_t(forced)).find("work"), std::string::npos);
    EXPECT_NE(std::string(buf, size_t(forced)).find("100%"), std::string::npos);
}

TEST(MeshCheck, SolidsTouchingAlongEdgesStaySeparateParts) {
    Mesh m = cube();
    m.append(cube(10, {10, 10, 0}));  // shares the vertical edge x = y = 10
    merge_vertices(m);
    MeshCheck c = check_mesh(m);
    EXPECT_EQ(c.non_manifold_edges, 1);
    EXPECT_EQ(c.parts, 2);
    // Shells as `prusa-slicer --info` counts them: a block touching a half cylinder along the
    // rim of a pocket (a closed loop of shared edges), and four checkerboard cubes touching along
    // edges.
    const std::string dual = std::string(FABSYNTH_SHARED_DATA) + "/meshes/dual/";
    EXPECT_EQ(check_mesh(read_stl(dual + "dual_cyl_a.stl")).parts, 2);
    EXPECT_EQ(check_mesh(read_stl(dual + "dual_checker_b.stl")).parts, 4);
}

TEST(Checked, NumbersOutsideTheirRangeOrNotFiniteAreInputErrors) {
    EXPECT_EQ(checked(2.5, {0, 10}, "x"), 2.5);
    EXPECT_THROW(checked(std::nan(""), {0, 10}, "x"), InputError);
    EXPECT_THROW(checked(1e308, {0, 10}, "x"), InputError);
    EXPECT_THROW(checked(0, {0, 10, true}, "x"), InputError);  // open lower end
    EXPECT_EQ(checked(0, {0, 10}, "x"), 0);
    try {
        checked(-18, {0, 500, true}, "--thickness (mm)");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), "--thickness (mm): -18 is outside (0, 500]");
    }
    EXPECT_EQ(parse_checked("12", {0, 100}, "n"), 12);
    for (const char* bad : {"", "12abc", "nan", "inf", "1e400", "0x"})
        EXPECT_THROW(parse_checked(bad, {-1e9, 1e9}, "n"), InputError) << bad;
    EXPECT_THROW(checked_int(9, 0, 2, "--criterion"), InputError);
}

TEST(Messages, LongValuesAreCutAndControlCharactersEscaped) {
    const std::string big(50'000'000, 'x');
    const std::string q = quote(big);
    EXPECT_LT(q.size(), 100u);
    EXPECT_NE(q.find("(50000000 bytes)"), std::string::npos);
    InputError e("f.ini", "setting 'a' = " + big + ": bad\nsecond line");
    EXPECT_LT(e.line().size(), 500u);
    EXPECT_EQ(e.line().find('\n'), std::string::npos);
    EXPECT_EQ(e.line().rfind("f.ini: setting 'a' = xxx", 0), 0u);
    EXPECT_NE(e.line().find("second line"), std::string::npos);  // the end is kept
}

TEST(Outputs, RefusesNonRegularTargetsInputsAndMissingDirectories) {
    ScratchDir dir;
    const std::string fifo = dir.file("fifo"), link = dir.file("link"), in = dir.file("in.stl");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    write_file_atomic(in, "mesh");
    fs::create_symlink("in.stl", link);
    EXPECT_THROW(check_output_file(fifo), InputError);
    EXPECT_THROW(write_file_atomic(fifo, "x"), InputError);  // AtomicFile refuses it too
    EXPECT_TRUE(fs::is_fifo(fifo));
    EXPECT_THROW(check_output_file(link), InputError);
    EXPECT_THROW(check_output_file(dir.file("./in.stl"), {in}), InputError);
    EXPECT_THROW(check_output_file(dir.file("no/such/x.json")), InputError);
    EXPECT_THROW(check_output_file(dir.path.string()), InputError);  // a directory
    check_output_file(dir.file("new.json"), {in});                   // fine, and nothing left
    EXPECT_EQ(read_file(in), "mesh");
    EXPECT_EQ(files_in(dir.path), 3u);
}

TEST(Outputs, NothingAppearsUntilCommitAndNothingStaysWithout) {
    ScratchDir dir;
    {
        Outputs out;
        write_file_atomic(out.file(dir.file("a.json")), "a");
        write_file_atomic(out.dir(dir.file("sub/outdir")) + "/b.png", "b");
        EXPECT_FALSE(fs::exists(dir.file("a.json")));
        EXPECT_FALSE(fs::exists(dir.file("sub")));
    }  // no commit: an error happened
    EXPECT_EQ(files_in(dir.path), 0u);
    fs::create_directories(dir.file("outdir"));
    write_file_atomic(dir.file("outdir/keep.txt"), "k");
    write_file_atomic(dir.file("outdir/b.png"), "old");
    Outputs out;
    write_file_atomic(out.file(dir.file("a.json")), "a");
    write_file_atomic(out.dir(dir.file("outdir")) + "/b.png", "new");
    out.commit();
    EXPECT_EQ(read_file(dir.file("a.json")), "a");
    EXPECT_EQ(read_file(dir.file("outdir/b.png")), "new");
    EXPECT_EQ(read_file(dir.file("outdir/keep.txt")), "k");
    EXPECT_EQ(files_in(dir.path), 2u);  // a.json and outdir: no staging left
}

TEST(Polygon, SelfCrossingEdgeFindsBowtiesNotSimpleRings) {
    EXPECT_EQ(self_crossing_edge({{0, 0}, {4, 0}, {4, 3}, {0, 3}}), -1);
    EXPECT_EQ(self_crossing_edge({{0, 0}, {4, 3}, {4, 0}, {0, 1}}), 0);
    EXPECT_GE(self_crossing_edge({{0, 0}, {4, 0}, {4, 0}, {0, 3}}), 0);  // repeated vertex
    Path star;  // 1000-gon: simple; then one vertex pulled across the ring
    for (int k = 0; k < 1000; ++k)
        star.push_back({std::cos(k * 2 * M_PI / 1000), std::sin(k * 2 * M_PI / 1000)});
    EXPECT_EQ(self_crossing_edge(star), -1);
    star[500] = {2, 0};
    EXPECT_GE(self_crossing_edge(star), 0);
}
