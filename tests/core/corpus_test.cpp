// Regression corpus: every file under tests/core/corpus/ (inputs the fuzzers once crashed on, and
// hand-made hostile files) must either load or throw InputError naming the file, nothing else.
// Each file's name says what it guards.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/mesh_io.h"
#include "support/cli.h"

using namespace fab;

TEST(Corpus, EveryFileLoadsOrIsAnInputError) {
    const std::filesystem::path dir =
        std::filesystem::path(FABSYNTH_SOURCE_DIR) / "tests/core/corpus";
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string path = entry.path().string();
        if (entry.path().extension() == ".md" || entry.is_directory()) continue;
        ++files;
        MeshReadLimits lim;
        lim.max_inflated_bytes = 64 << 20;
        try {
            if (entry.path().extension() == ".json")
                read_json_file(path);
            else
                read_model(path, lim);
        } catch (const InputError& e) {
            EXPECT_EQ(e.file().substr(0, path.size()), path) << e.line();
        } catch (const std::exception& e) {
            ADD_FAILURE() << path << ": not an InputError: " << e.what();
        }
    }
    EXPECT_GE(files, 1);
}

// commands/<command>/*: inputs of one subcommand that once escaped as an internal error (a
// JSON field of the wrong type, a coordinate Clipper refuses, a raster too large to allocate). Each
// must give exit code 2, one error line naming the file, and no output.
TEST(Corpus, CommandInputsWithWrongTypesExitTwoNamingTheFile) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(FABSYNTH_SOURCE_DIR) / "tests/core/corpus/commands";
    const fs::path tmp = fab::test::fresh_temp_dir("corpus");
    int files = 0;
    for (const auto& command : fs::directory_iterator(dir))
        for (const auto& entry : fs::directory_iterator(command.path())) {
            ++files;
            const std::string cmd = command.path().filename().string(),
                              path = entry.path().string();
            const fs::path out = tmp / "out";
            auto run =
                fab::test::run_fabsynth(cmd + " " + path + " -o " + out.string(), tmp / "err.txt");
            EXPECT_EQ(run.code, 2) << path;
            EXPECT_EQ(run.err.rfind("fabsynth: error: " + path + ": ", 0), 0u) << run.err;
            EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
            EXPECT_FALSE(fs::exists(out)) << path;
        }
    EXPECT_GE(files, 10);
    fs::remove_all(tmp);
}
