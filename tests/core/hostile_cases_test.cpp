// The hostile-input corpus of issue 19: tests/core/corpus/cases/*.case, one file per finding.
// A case names a command line (inputs from tests/core/corpus/inputs/), what to set up first in
// its own temporary directory (a FIFO, a symbolic link, a device node, a file that must survive),
// and what must come out: exit 2 with one error line "fabsynth: error: WHO: ..." (or the exit code
// given), nothing new or changed in the directory, within the time limit. Format:
//   # what it guards (comment lines)
//   setup: fifo out.gcode | symlink link target | device name | file name | copy INPUT name
//   run: slice {inputs}/cube.stl -o {tmp}/out.gcode      ({tmp}, {inputs} substituted)
//   error: {tmp}/out.gcode          (what the error line names; required for exit 2)
//   contains: TEXT                  (optional: a part of the message)
//   exit: 0                         (optional: another exit code, e.g. a case that must work)
//   signal: INT 1.5                 (optional: send SIGINT after 1.5 s; the run must end by it)
//   seconds: 10                     (optional time limit, default 10)
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "support/cli.h"

namespace fs = std::filesystem;

namespace {

struct Case {
    std::vector<std::string> setup;
    std::string run, error, contains;
    int exit_code = 2;
    int signal = 0;
    double signal_after = 0, seconds = 10;
};

std::string substitute(std::string s, const fs::path& tmp, const fs::path& inputs) {
    for (auto [key, value] : {std::pair{std::string("{tmp}"), tmp.string()},
                              std::pair{std::string("{inputs}"), inputs.string()}})
        for (size_t k; (k = s.find(key)) != std::string::npos;) s.replace(k, key.size(), value);
    return s;
}

Case read_case(const fs::path& file, const fs::path& tmp, const fs::path& inputs) {
    Case c;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        const size_t colon = line.find(": ");
        if (colon == std::string::npos) continue;
        const std::string key = line.substr(0, colon),
                          value = substitute(line.substr(colon + 2), tmp, inputs);
        if (key == "setup") c.setup.push_back(value);
        if (key == "run") c.run = value;
        if (key == "error") c.error = value;
        if (key == "contains") c.contains = value;
        if (key == "exit") c.exit_code = std::stoi(value);
        if (key == "seconds") c.seconds = std::stod(value);
        if (key == "signal") {
            std::istringstream v(value);
            std::string name;
            v >> name >> c.signal_after;
            c.signal = name == "TERM" ? SIGTERM : SIGINT;
        }
    }
    return c;
}

// Builds what `setup` asks for; false when this machine cannot (a device node needs root).
bool set_up(const std::string& line, const fs::path& tmp, const fs::path& inputs) {
    std::istringstream in(line);
    std::string kind, a, b;
    in >> kind >> a >> b;
    const fs::path p = tmp / a;
    if (kind == "fifo") return ::mkfifo(p.c_str(), 0644) == 0;
    if (kind == "device") return ::mknod(p.c_str(), S_IFCHR | 0644, makedev(1, 7)) == 0;
    if (kind == "file") return bool(std::ofstream(p) << "keep me\n");
    if (kind == "symlink") {
        std::ofstream(tmp / b) << "keep me\n";
        fs::create_symlink(b, p);
        return true;
    }
    if (kind == "copy") {
        fs::copy_file(inputs / a, tmp / b);
        return true;
    }
    ADD_FAILURE() << "unknown setup " << line;
    return false;
}

// Every entry of the directory, with its type and (for regular files) its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        struct stat st {};
        ::lstat(e.path().c_str(), &st);
        std::string what = std::to_string(st.st_mode & S_IFMT);
        if (S_ISREG(st.st_mode)) what.append(1, ':').append(fab::test::slurp(e.path()));
        out[fs::relative(e.path(), dir).string()] = what;
    }
    return out;
}

// Runs the command line; returns the wait status. Sends `c.signal` after `c.signal_after`.
int run_case(const Case& c, const fs::path& err, double& seconds) {
    const std::string cmd = "exec timeout -s KILL " + std::to_string(int(c.seconds * 3 + 5)) + " " +
                            std::string(FABSYNTH_BINARY) + " " + c.run + " --quiet >/dev/null 2>" +
                            err.string();
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    if (c.signal) {
        std::this_thread::sleep_for(std::chrono::duration<double>(c.signal_after));
        // sh exec'd timeout, which passes the signal on to fabsynth and exits by it too.
        ::kill(pid, c.signal);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return status;
}

}  // namespace

TEST(HostileCorpus, EveryCaseExitsTwoWithOneLineAndLeavesNothing) {
    const fs::path corpus = fs::path(FABSYNTH_SOURCE_DIR) / "tests/core/corpus";
    const fs::path inputs = corpus / "inputs";
    const fs::path root = fab::test::fresh_temp_dir("hostile");
    int cases = 0;
    for (const auto& entry : fs::directory_iterator(corpus / "cases")) {
        if (entry.path().extension() != ".case") continue;
        ++cases;
        const std::string name = entry.path().filename().string();
        const fs::path tmp = root / entry.path().stem();
        fs::create_directories(tmp);
        const Case c = read_case(entry.path(), tmp, inputs);
        bool ready = true;
        for (const std::string& s : c.setup) ready = ready && set_up(s, tmp, inputs);
        if (!ready) {
            std::printf("skipped %s: its setup needs root\n", name.c_str());
            continue;
        }
        const auto before = snapshot(tmp);
        const fs::path err = root / (entry.path().stem().string() + ".err");
        double seconds = 0;
        const int status = run_case(c, err, seconds);
        const std::string text = fab::test::slurp(err);
        EXPECT_LE(seconds, c.seconds) << name << " took " << seconds << " s";
        if (c.signal) {
            EXPECT_TRUE(WIFSIGNALED(status) ||
                        (WIFEXITED(status) && WEXITSTATUS(status) == 128 + c.signal))
                << name << ": status " << status;
        } else {
            ASSERT_TRUE(WIFEXITED(status))
                << name << " was killed (signal " << WTERMSIG(status) << ")";
            EXPECT_EQ(WEXITSTATUS(status), c.exit_code) << name << ": " << text;
        }
        if (c.exit_code == 2 && !c.signal) {
            EXPECT_EQ(text.rfind("fabsynth: error: " + c.error + ": ", 0), 0u)
                << name << ": " << text;
            EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << name << ": " << text;
            EXPECT_LE(text.size(), 1000u) << name << ": the error line repeats a long value";
            if (!c.contains.empty()) {
                EXPECT_NE(text.find(c.contains), std::string::npos) << name << ": " << text;
            }
        }
        if (c.exit_code == 2) {
            EXPECT_EQ(snapshot(tmp), before) << name << ": output left or input changed";
        }
    }
    EXPECT_GE(cases, 22);
    fs::remove_all(root);
}
