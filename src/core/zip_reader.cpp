// ZIP central-directory parsing and entry inflation (APPNOTE.TXT 6.3: sections 4.3.7, 4.3.12,
// 4.3.14-16 and the ZIP64 extra field 4.5.3). Every offset and size is checked against the input.
#include "core/zip_reader.h"

#include <zlib.h>

#include <algorithm>
#include <set>

#include "core/error.h"

namespace fab {

namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50, kCentralSig = 0x02014b50, kEndSig = 0x06054b50,
                        kEnd64Sig = 0x06064b50, kLocator64Sig = 0x07064b50;
constexpr std::uint32_t kMax32 = 0xFFFFFFFFu;

// Little-endian reads at an offset, throwing when the bytes are not there.
struct Bytes {
    std::string_view b;
    const std::string& file;
    void need(std::uint64_t at, std::uint64_t n) const {
        if (at > b.size() || n > b.size() - at)
            throw InputError(file, "corrupt ZIP archive: structure runs past the end of the file");
    }
    std::uint64_t le(std::uint64_t at, int n) const {
        need(at, std::uint64_t(n));
        std::uint64_t v = 0;
        for (int k = n - 1; k >= 0; --k) v = v << 8 | static_cast<unsigned char>(b[at + k]);
        return v;
    }
    std::uint32_t u32(std::uint64_t at) const { return std::uint32_t(le(at, 4)); }
    std::uint16_t u16(std::uint64_t at) const { return std::uint16_t(le(at, 2)); }
    std::uint64_t u64(std::uint64_t at) const { return le(at, 8); }
};

bool safe_name(std::string_view n) {
    if (n.empty() || n.front() == '/' || n.find('\\') != n.npos || n.find('\0') != n.npos ||
        n.find(':') != n.npos)
        return false;
    size_t start = 0;
    while (start <= n.size()) {
        size_t end = std::min(n.find('/', start), n.size());
        if (n.substr(start, end - start) == "..") return false;
        start = end + 1;
    }
    return true;
}

bool iequal(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

// Offset of the end-of-central-directory record: the last signature whose comment fits.
std::uint64_t find_end_record(const Bytes& in) {
    const std::uint64_t n = in.b.size();
    if (n < 22) throw InputError(in.file, "not a ZIP archive (too short)");
    std::uint64_t lowest = n > 22 + 65535 ? n - 22 - 65535 : 0;
    for (std::uint64_t at = n - 22 + 1; at-- > lowest;)
        if (in.u32(at) == kEndSig && at + 22 + in.u16(at + 20) <= n) return at;
    throw InputError(in.file, "not a ZIP archive (no end of central directory)");
}

// Reads the ZIP64 extended-information extra field for the values saturated at 0xFFFFFFFF.
void apply_zip64_extra(const Bytes& in, std::uint64_t at, std::uint64_t len, ZipEntry& e,
                       bool need_size, bool need_csize, bool need_offset) {
    std::uint64_t end = at + len;
    while (at + 4 <= end) {
        std::uint16_t id = in.u16(at), n = in.u16(at + 2);
        std::uint64_t p = at + 4;
        if (p + n > end) break;
        if (id == 0x0001) {
            auto take = [&](std::uint64_t& v) {
                if (p + 8 > at + 4 + n)
                    throw InputError(in.file, "corrupt ZIP archive: short ZIP64 extra field");
                v = in.u64(p);
                p += 8;
            };
            if (need_size) take(e.size);
            if (need_csize) take(e.compressed_size);
            if (need_offset) take(e.local_offset);
            return;
        }
        at = p + n;
    }
    throw InputError(in.file,
                     "corrupt ZIP archive: missing ZIP64 extra field for '" + e.name + "'");
}

}  // namespace

bool looks_like_zip(std::string_view b) {
    return b.size() >= 4 && b[0] == 'P' && b[1] == 'K' &&
           ((b[2] == 3 && b[3] == 4) || (b[2] == 5 && b[3] == 6));
}

ZipReader::ZipReader(std::string_view bytes, std::string file, const MeshReadLimits& limits)
    : bytes_(bytes), file_(std::move(file)), limits_(limits) {
    Bytes in{bytes_, file_};
    std::uint64_t end = find_end_record(in);
    if (in.u16(end + 4) != 0 || in.u16(end + 6) != 0)
        throw InputError(file_, "multi-volume ZIP archives are not supported");
    std::uint64_t count = in.u16(end + 10), cd_size = in.u32(end + 12),
                  cd_offset = in.u32(end + 16);
    if (count == 0xFFFF || cd_size == kMax32 || cd_offset == kMax32) {
        if (end < 20 || in.u32(end - 20) != kLocator64Sig)
            throw InputError(file_, "corrupt ZIP archive: ZIP64 locator missing");
        std::uint64_t rec = in.u64(end - 20 + 8);
        if (in.u32(rec) != kEnd64Sig)
            throw InputError(file_, "corrupt ZIP archive: bad ZIP64 record");
        count = in.u64(rec + 32);
        cd_size = in.u64(rec + 40);
        cd_offset = in.u64(rec + 48);
    }
    if (count > std::uint64_t(limits_.max_entries))
        throw InputError(file_, "ZIP archive has " + std::to_string(count) +
                                    " entries, over the limit of " +
                                    std::to_string(limits_.max_entries));
    in.need(cd_offset, cd_size);
    std::set<std::string> lower_names;
    std::uint64_t at = cd_offset, cd_end = cd_offset + cd_size;
    for (std::uint64_t k = 0; k < count; ++k) {
        if (at + 46 > cd_end || in.u32(at) != kCentralSig)
            throw InputError(
                file_, "corrupt ZIP archive: bad central directory entry " + std::to_string(k));
        ZipEntry e;
        std::uint16_t flags = in.u16(at + 8);
        e.method = in.u16(at + 10);
        e.crc = in.u32(at + 16);
        e.compressed_size = in.u32(at + 20);
        e.size = in.u32(at + 24);
        std::uint64_t name_len = in.u16(at + 28), extra_len = in.u16(at + 30),
                      comment_len = in.u16(at + 32);
        e.local_offset = in.u32(at + 42);
        if (at + 46 + name_len + extra_len + comment_len > cd_end)
            throw InputError(file_,
                             "corrupt ZIP archive: central directory entry runs past its end");
        e.name = std::string(bytes_.substr(at + 46, name_len));
        if (!safe_name(e.name))
            throw InputError(file_, "ZIP entry with an unsafe name '" + e.name + "'");
        if (flags & 1) e.method = -1;  // encrypted: refused on read
        bool s = e.size == kMax32, c = e.compressed_size == kMax32, o = e.local_offset == kMax32;
        if (s || c || o) apply_zip64_extra(in, at + 46 + name_len, extra_len, e, s, c, o);
        std::string lower = e.name;
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char ch) { return char(std::tolower(ch)); });
        if (!lower_names.insert(lower).second)
            throw InputError(file_, "ZIP archive holds '" + e.name + "' twice");
        entries_.push_back(std::move(e));
        at += 46 + name_len + extra_len + comment_len;
    }
}

const ZipEntry* ZipReader::find(std::string_view name) const {
    if (!name.empty() && name.front() == '/') name.remove_prefix(1);
    for (const ZipEntry& e : entries_)
        if (iequal(e.name, name)) return &e;
    return nullptr;
}

std::string ZipReader::read(const ZipEntry& e) {
    const std::string what = "ZIP entry '" + e.name + "'";
    if (e.method == -1) throw InputError(file_, what + " is encrypted");
    if (e.method != 0 && e.method != 8)
        throw InputError(file_,
                         what + " uses unsupported compression method " + std::to_string(e.method));
    if (e.size > std::uint64_t(limits_.max_inflated_bytes - inflated_total_))
        throw InputError(file_, "ZIP archive inflates to more than " +
                                    std::to_string(limits_.max_inflated_bytes) + " bytes");
    if (e.size > 0 &&
        (e.compressed_size == 0 || double(e.size) / double(e.compressed_size) > limits_.max_ratio))
        throw InputError(file_, what + " has a compression ratio over " +
                                    std::to_string(int(limits_.max_ratio)));
    Bytes in{bytes_, file_};
    if (in.u32(e.local_offset) != kLocalSig)
        throw InputError(file_, "corrupt ZIP archive: bad local header of " + what);
    std::uint64_t data =
        e.local_offset + 30 + in.u16(e.local_offset + 26) + in.u16(e.local_offset + 28);
    in.need(data, e.compressed_size);
    std::string_view src = bytes_.substr(data, e.compressed_size);
    std::string out;
    if (e.method == 0) {
        if (e.compressed_size != e.size) throw InputError(file_, what + ": stored size mismatch");
        out.assign(src);
    } else {
        out.resize(e.size);
        z_stream z{};
        if (inflateInit2(&z, -MAX_WBITS) != Z_OK)
            throw std::runtime_error("zlib inflateInit2 failed");
        z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(src.data()));
        z.next_out = reinterpret_cast<Bytef*>(out.data());
        std::uint64_t in_left = src.size(), out_left = out.size();
        unsigned char spare;  // room for one byte past the declared size: detects a lying header
        int rc = Z_OK;
        while (rc == Z_OK && z.total_out <= e.size) {
            if (z.avail_in == 0 && in_left > 0) {
                z.avail_in = uInt(std::min<std::uint64_t>(in_left, 1u << 30));
                in_left -= z.avail_in;
            }
            if (z.avail_out == 0 && out_left > 0) {
                z.avail_out = uInt(std::min<std::uint64_t>(out_left, 1u << 30));
                out_left -= z.avail_out;
            } else if (z.avail_out == 0) {
                z.next_out = &spare;
                z.avail_out = 1;
            }
            rc = inflate(&z, Z_NO_FLUSH);
        }
        bool ok = rc == Z_STREAM_END && z.total_out == e.size;
        inflateEnd(&z);
        if (rc == Z_DATA_ERROR)
            throw InputError(file_, "corrupt ZIP archive: bad deflate data in " + what);
        if (!ok)
            throw InputError(
                file_, "corrupt ZIP archive: " + what + " does not inflate to its declared size");
    }
    std::uint64_t crc = 0;
    for (size_t at = 0; at < out.size(); at += 1u << 30) {
        size_t n = std::min<size_t>(out.size() - at, 1u << 30);
        crc = crc32(crc, reinterpret_cast<const Bytef*>(out.data() + at), uInt(n));
    }
    if (crc != e.crc) throw InputError(file_, "corrupt ZIP archive: CRC mismatch in " + what);
    inflated_total_ += (long long)e.size;
    return out;
}

}  // namespace fab
