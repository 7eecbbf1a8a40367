#include "core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/outputs.h"

namespace fab {

namespace {

// rename() replaces whatever has the target's name: a FIFO, a device node such as /dev/full,
// a symbolic link. Only a regular file or nothing may be replaced.
void check_replaceable(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return;
    if (S_ISLNK(st.st_mode))
        throw InputError(path, "is a symbolic link; give the path of a regular file");
    if (!S_ISREG(st.st_mode)) throw InputError(path, "is not a regular file; cannot write it");
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    check_replaceable(path_);
    temp_ = path_ + ".tmp." + std::to_string(::getpid());
    file_ = std::fopen(temp_.c_str(), "wb");
    if (!file_) throw InputError(path_, std::string("cannot write: ") + std::strerror(errno));
    register_temp(temp_);
}

AtomicFile::~AtomicFile() {
    if (file_) std::fclose(static_cast<FILE*>(file_));
    if (!committed_) std::remove(temp_.c_str());
    unregister_temp(temp_);
}

void AtomicFile::write(std::string_view bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), static_cast<FILE*>(file_)) != bytes.size())
        throw InputError(path_, std::string("write failed: ") + std::strerror(errno));
}

void AtomicFile::commit() {
    FILE* f = static_cast<FILE*>(file_);
    file_ = nullptr;
    if (std::fclose(f) != 0) throw InputError(path_, "write failed on close");
    check_replaceable(path_);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
        throw InputError(path_, std::string("cannot rename into place: ") + std::strerror(errno));
    committed_ = true;
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
    AtomicFile f(path);
    f.write(bytes);
    f.commit();
}

std::string read_file(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open for reading");
    // Read in blocks into one string (a stringstream copies the whole file once more: 0.1-0.3 s
    // on a 17 MB G-code); the size is only a hint, so files that grow or are pipes still work.
    std::string text;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) text.reserve(size_t(size));
    char block[1 << 16];
    while (in.read(block, sizeof block) || in.gcount() > 0) text.append(block, size_t(in.gcount()));
    if (in.bad()) throw InputError(path, "read error");
    return text;
}

}  // namespace fab
