// A small ZIP reader for 3MF/AMF archives, over zlib. Archives are hostile input: the central
// directory is bounds-checked, entry names must be plain relative paths, only stored and deflated
// entries are read, and the entry count, the inflated bytes and the compression ratio are capped.
// Nothing is ever written to disk or executed.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/mesh_io.h"

namespace fab {

struct ZipEntry {
    std::string name;
    int method = 0;  // 0 stored, 8 deflate
    std::uint32_t crc = 0;
    std::uint64_t compressed_size = 0, size = 0, local_offset = 0;
};

// True when the bytes start like a ZIP archive (local header or empty-archive signature).
bool looks_like_zip(std::string_view bytes);

class ZipReader {
  public:
    // Parses the central directory of `bytes` (which must outlive the reader); `file` names the
    // archive in errors. Throws InputError on anything malformed or over the limits.
    ZipReader(std::string_view bytes, std::string file, const MeshReadLimits& limits = {});

    const std::vector<ZipEntry>& entries() const { return entries_; }
    // Finds an entry by name, ASCII case-insensitively (OPC part names); a leading '/' is ignored.
    const ZipEntry* find(std::string_view name) const;
    // Inflates one entry, checking its size, ratio, CRC and the archive's running total.
    std::string read(const ZipEntry& entry);

  private:
    std::string_view bytes_;
    std::string file_;
    MeshReadLimits limits_;
    std::vector<ZipEntry> entries_;
    long long inflated_total_ = 0;
};

}  // namespace fab
