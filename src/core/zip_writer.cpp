// ZIP writing (APPNOTE.TXT 6.3 sections 4.3.7, 4.3.12, 4.3.16), no ZIP64: entries are < 4 GB.
#include "core/zip_writer.h"

#include <zlib.h>

#include <cstdint>
#include <initializer_list>
#include <stdexcept>

namespace fab {

namespace {

struct Field {
    std::uint64_t value;
    int bytes;
};

// Appends little-endian fields.
void put(std::string& out, std::initializer_list<Field> fields) {
    for (const Field& f : fields)
        for (int k = 0; k < f.bytes; ++k) out.push_back(char((f.value >> (8 * k)) & 0xFF));
}

std::string deflate_raw(const std::string& data) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw std::runtime_error("zlib deflateInit2 failed");
    std::string out(deflateBound(&z, uLong(data.size())), '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = uInt(data.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    int rc = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    if (rc != Z_STREAM_END) throw std::runtime_error("zlib deflate failed");
    return out;
}

}  // namespace

std::string make_zip(const std::vector<ZipFile>& files, bool compress) {
    if (files.size() >= 0xFFFF) throw std::runtime_error("make_zip: too many entries");
    const std::uint16_t dos_time = 0, dos_date = (1 << 5) | 1;  // 1980-01-01 00:00
    std::string out, central;
    for (const ZipFile& f : files) {
        if (f.data.size() >= 0xFFFFFFFFu || out.size() >= 0xFFFFFFFFu)
            throw std::runtime_error("make_zip: archive over 4 GB");
        std::uint32_t crc = std::uint32_t(
            crc32(0, reinterpret_cast<const Bytef*>(f.data.data()), uInt(f.data.size())));
        std::string packed = compress ? deflate_raw(f.data) : std::string();
        bool deflated = compress && packed.size() < f.data.size();
        const std::string& body = deflated ? packed : f.data;
        // The fields local and central headers share (APPNOTE 4.3.7 / 4.3.12).
        auto header = [&](std::string& h) {
            put(h, {{20, 2},                  // version needed: 2.0
                    {0x0800, 2},              // flags: UTF-8 names
                    {deflated ? 8u : 0u, 2},  // method
                    {dos_time, 2},
                    {dos_date, 2},
                    {crc, 4},
                    {body.size(), 4},
                    {f.data.size(), 4},
                    {f.name.size(), 2},
                    {0, 2}});  // extra field length
        };
        std::uint64_t offset = out.size();
        put(out, {{0x04034b50, 4}});
        header(out);
        out += f.name;
        out += body;
        put(central, {{0x02014b50, 4}, {20, 2}});  // signature, version made by
        header(central);
        put(central,
            {{0, 2}, {0, 2}, {0, 2}, {0, 4}, {offset, 4}});  // comment, disk, attrs, offset
        central += f.name;
    }
    std::uint64_t cd_offset = out.size();
    out += central;
    put(out, {{0x06054b50, 4},
              {0, 2},
              {0, 2},
              {files.size(), 2},
              {files.size(), 2},
              {central.size(), 4},
              {cd_offset, 4},
              {0, 2}});
    return out;
}

}  // namespace fab
