// .phz: a zip archive holding scene.phn. A small zip reader over zlib (stored and deflated
// entries), reading the central directory; sizes are capped because archives are hostile input.
#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "core/atomic_file.h"
#include "core/error.h"
#include "mechanism/algodoo_import.h"

namespace fab::mechanism {

namespace {

uint32_t le(const std::string& s, size_t at, int bytes, const std::string& file) {
    if (at + static_cast<size_t>(bytes) > s.size()) throw InputError(file, "truncated zip archive");
    uint32_t v = 0;
    for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
    return v;
}

}  // namespace

std::string read_zip_entry(const std::string& z, const std::string& entry, const std::string& file,
                           size_t max_bytes) {
    // End of central directory: the last "PK\5\6" within the final 64 KiB + 22 bytes.
    if (z.size() < 22) throw InputError(file, "not a zip archive (too short)");
    size_t eocd = std::string::npos;
    for (size_t k = z.size() - 22 + 1; k-- > 0 && z.size() - k < 65558;)
        if (z.compare(k, 4, "PK\x05\x06") == 0) { eocd = k; break; }
    if (eocd == std::string::npos) throw InputError(file, "not a zip archive (no central directory)");
    uint32_t count = le(z, eocd + 10, 2, file), cd = le(z, eocd + 16, 4, file);
    if (count > 10000) throw InputError(file, "zip archive has too many entries");
    size_t at = cd;
    for (uint32_t e = 0; e < count; ++e) {
        if (le(z, at, 4, file) != 0x02014b50) throw InputError(file, "corrupt zip central directory");
        uint32_t method = le(z, at + 10, 2, file), csize = le(z, at + 20, 4, file),
                 usize = le(z, at + 24, 4, file), nlen = le(z, at + 28, 2, file),
                 xlen = le(z, at + 30, 2, file), clen = le(z, at + 32, 2, file),
                 local = le(z, at + 42, 4, file);
        if (at + 46 + nlen > z.size()) throw InputError(file, "truncated zip archive");
        std::string name = z.substr(at + 46, nlen);
        at += 46 + nlen + xlen + clen;
        if (name != entry) continue;
        if (usize > max_bytes) throw InputError(file, entry + " is too large once inflated");
        if (le(z, local, 4, file) != 0x04034b50) throw InputError(file, "corrupt zip local header");
        size_t data = local + 30 + le(z, local + 26, 2, file) + le(z, local + 28, 2, file);
        if (data + csize > z.size()) throw InputError(file, "truncated zip entry " + entry);
        if (method == 0) return z.substr(data, csize);
        if (method != 8) throw InputError(file, entry + ": unsupported zip compression method");
        if (csize > 0 && usize / std::max<uint32_t>(csize, 1) > 1000)
            throw InputError(file, entry + ": compression ratio is implausibly high");
        std::string out(usize, '\0');
        z_stream zs{};
        if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw std::runtime_error("zlib init failed");
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(z.data() + data));
        zs.avail_in = csize;
        zs.next_out = reinterpret_cast<Bytef*>(out.data());
        zs.avail_out = usize;
        int rc = inflate(&zs, Z_FINISH);
        inflateEnd(&zs);
        if (rc != Z_STREAM_END || zs.total_out != usize) throw InputError(file, entry + ": corrupt deflate data");
        return out;
    }
    throw InputError(file, "zip archive has no " + entry);
}

Scene read_phz(const std::string& path) {
    return parse_phn(read_zip_entry(read_file(path), "scene.phn", path), path);
}

}  // namespace fab::mechanism
