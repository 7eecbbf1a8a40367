// Regression corpus: every file under tests/core/corpus/ (inputs the fuzzers once crashed on, and
// hand-made hostile files) must either load or throw InputError naming the file, nothing else.
// Each file's name says what it guards.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/mesh_io.h"

using namespace fab;

TEST(Corpus, EveryFileLoadsOrIsAnInputError) {
    const std::filesystem::path dir =
        std::filesystem::path(FABSYNTH_SOURCE_DIR) / "tests/core/corpus";
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string path = entry.path().string();
        if (entry.path().extension() == ".md") continue;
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
