#include "core/outputs.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "core/error.h"

namespace fab {

namespace fs = std::filesystem;

namespace {

std::mutex& temp_mutex() {
    static std::mutex m;
    return m;
}
std::set<std::string>& temp_paths() {
    static std::set<std::string> s;
    return s;
}

sigset_t cleanup_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    return set;
}

// The signal thread: a normal thread (not a handler), so removing directories is safe here.
[[noreturn]] void wait_and_clean(sigset_t set) {
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    {
        std::lock_guard<std::mutex> lock(temp_mutex());
        for (const std::string& p : temp_paths()) {
            std::error_code ec;
            fs::remove_all(p, ec);
        }
    }
    ::signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(sig);  // ends the process as the signal would have, for the caller to see
    ::_exit(128 + sig);
}

std::string parent_of(const std::string& path) {
    const fs::path p = fs::path(path).parent_path();
    return p.empty() ? "." : p.string();
}

std::string temp_name(const std::string& target) {
    return target + ".tmp." + std::to_string(::getpid());
}

bool same_file(const std::string& a, const std::string& b) {
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

void install_signal_cleanup() {
    sigset_t set = cleanup_signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread(wait_and_clean, set).detach();
}

void register_temp(const std::string& path) {
    std::lock_guard<std::mutex> lock(temp_mutex());
    temp_paths().insert(path);
}

void unregister_temp(const std::string& path) {
    std::lock_guard<std::mutex> lock(temp_mutex());
    temp_paths().erase(path);
}

void check_output_file(const std::string& path, const std::vector<std::string>& inputs) {
    if (path.empty()) throw InputError("", "an output path is empty");
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0) {
        if (S_ISLNK(st.st_mode))
            throw InputError(path,
                             "is a symbolic link; give the path of a regular file (renaming "
                             "the output into place would replace the link)");
        if (S_ISDIR(st.st_mode)) throw InputError(path, "is a directory, expected a file");
        if (!S_ISREG(st.st_mode))
            throw InputError(path,
                             "is not a regular file (a FIFO, socket or device); outputs "
                             "are written to regular files only");
        for (const std::string& in : inputs)
            if (same_file(path, in))
                throw InputError(path,
                                 "is also an input of this command; write the output "
                                 "to another file");
    }
    const std::string dir = parent_of(path);
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(path, "directory " + quote(dir, 200) + " does not exist");
    // Creating a file there is the only reliable test (/proc, read-only mounts, root's rights).
    const std::string probe = temp_name(path) + ".probe";
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0)
        throw InputError(path, std::string("cannot create a file there: ") + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
}

Outputs::Outputs(std::vector<std::string> inputs) : inputs_(std::move(inputs)) {}

Outputs::~Outputs() {
    if (committed_) return;
    for (const Staged& s : staged_) {
        std::error_code ec;
        fs::remove_all(s.temp, ec);
        unregister_temp(s.temp);
    }
}

std::string Outputs::file(const std::string& path) {
    check_output_file(path, inputs_);
    for (const Staged& s : staged_)
        if (s.target == path) throw InputError(path, "is given as two outputs of this command");
    staged_.push_back({path, temp_name(path), false});
    register_temp(staged_.back().temp);
    return staged_.back().temp;
}

std::string Outputs::dir(const std::string& path) {
    if (path.empty()) throw InputError("", "an output directory path is empty");
    std::error_code ec;
    fs::path target = fs::absolute(path, ec);
    if (fs::is_symlink(target, ec)) target = fs::canonical(target, ec);  // write inside its target
    if (fs::exists(target, ec) && !fs::is_directory(target, ec))
        throw InputError(path, "exists and is not a directory");
    // Built in the nearest existing ancestor so that the final rename stays on one file system.
    fs::path base = target.parent_path();
    while (!base.empty() && !fs::exists(base, ec)) base = base.parent_path();
    if (!fs::is_directory(base, ec))
        throw InputError(path, "its parent " + quote(base.string(), 200) + " is not a directory");
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "." + string here.
    std::string name = ".";
    name += target.filename().string();
    name += ".tmp." + std::to_string(::getpid());
    const std::string temp = (base / name).string();
    fs::remove_all(temp, ec);
    if (::mkdir(temp.c_str(), 0755) != 0)
        throw InputError(path,
                         std::string("cannot create a directory there: ") + std::strerror(errno));
    register_temp(temp);
    staged_.push_back({target.string(), temp, true});
    return temp;
}

namespace {

// Moves the entries of `from` into the existing directory `to`, file by file.
void merge_into(const fs::path& from, const fs::path& to) {
    for (const auto& e : fs::directory_iterator(from)) {
        const fs::path dest = to / e.path().filename();
        std::error_code ec;
        if (e.is_directory() && fs::is_directory(dest, ec) && !fs::is_symlink(dest, ec)) {
            merge_into(e.path(), dest);
            continue;
        }
        fs::rename(e.path(), dest, ec);
        if (ec)
            throw InputError(dest.string(), "cannot move the output into place: " + ec.message());
    }
}

}  // namespace

void Outputs::commit() {
    for (const Staged& s : staged_) {
        std::error_code ec;
        if (!s.is_dir) {
            check_output_file(s.target, inputs_);  // still a regular file or nothing
            if (std::rename(s.temp.c_str(), s.target.c_str()) != 0)
                throw InputError(s.target,
                                 std::string("cannot rename into place: ") + std::strerror(errno));
        } else {
            fs::create_directories(fs::path(s.target).parent_path(), ec);
            if (fs::is_directory(s.target, ec)) {
                merge_into(s.temp, s.target);
                fs::remove_all(s.temp, ec);
            } else if (::rename(s.temp.c_str(), s.target.c_str()) != 0) {
                throw InputError(s.target,
                                 std::string("cannot move the output directory into place: ") +
                                     std::strerror(errno));
            }
        }
        unregister_temp(s.temp);
    }
    committed_ = true;
}

}  // namespace fab
