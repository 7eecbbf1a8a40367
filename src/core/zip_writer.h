// Writing small ZIP archives (for 3MF): stored or deflated entries, fixed timestamps so the same
// content always gives the same bytes.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace fab {

struct ZipFile {
    std::string name, data;
};

// The bytes of a ZIP archive holding `files` in order; `deflate` compresses each entry (zlib
// level 6) unless that would not make it smaller.
std::string make_zip(const std::vector<ZipFile>& files, bool deflate = true);

}  // namespace fab
