#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace fab {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    temp_ = path_ + ".tmp." + std::to_string(::getpid());
    file_ = std::fopen(temp_.c_str(), "wb");
    if (!file_) throw InputError(path_, std::string("cannot write: ") + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (file_) std::fclose(static_cast<FILE*>(file_));
    if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::write(std::string_view bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), static_cast<FILE*>(file_)) != bytes.size())
        throw InputError(path_, std::string("write failed: ") + std::strerror(errno));
}

void AtomicFile::commit() {
    FILE* f = static_cast<FILE*>(file_);
    file_ = nullptr;
    if (std::fclose(f) != 0) throw InputError(path_, "write failed on close");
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
