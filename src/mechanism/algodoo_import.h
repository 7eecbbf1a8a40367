// Algodoo scenes (.phn text, .phz zip holding scene.phn) → Scene, in mm (Algodoo uses metres).
// See ../shared/reference/algodoo-format.md: geometries sharing a body id form one part, glued
// geometries (or body 0) are static, hinges and fixjoints reference geomIDs (0 = background).
#pragma once
#include <string>

#include "mechanism/scene.h"

namespace fab::mechanism {

Scene parse_phn(const std::string& text, const std::string& file);
Scene read_phz(const std::string& path);
// The bytes of `entry` inside a zip archive, read with core's ZipReader (stored or deflated;
// size, ratio and CRC checked); InputError if the archive is malformed or the entry missing.
std::string read_zip_entry(const std::string& archive_bytes, const std::string& entry,
                           const std::string& file, size_t max_bytes = 64u << 20);

}  // namespace fab::mechanism
