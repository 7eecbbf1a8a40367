// What the end-to-end tests of every module need: a fresh temporary directory, running the
// built `fabsynth` (FABSYNTH_BINARY) with its exit code and error text, reading a file whole.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fab::test {

// An empty directory of its own per test and process (tests run in parallel under CTest).
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
    auto d = std::filesystem::temp_directory_path() /
             ("fabsynth_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

struct CliOutcome {
    int code = -1;    // exit code, -1 when killed by a signal
    std::string err;  // what it wrote on stderr
};

// Runs `fabsynth ARGS --quiet`, stdout discarded; stderr kept in `err_file` (or discarded).
inline CliOutcome run_fabsynth(const std::string& args,
                               const std::filesystem::path& err_file = {}) {
    const std::string err = err_file.empty() ? "/dev/null" : err_file.string();
    const std::string cmd =
        std::string(FABSYNTH_BINARY) + " " + args + " --quiet >/dev/null 2>" + err;
    const int status = std::system(cmd.c_str());
    CliOutcome out;
    out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (!err_file.empty()) out.err = slurp(err_file);
    return out;
}

}  // namespace fab::test
