// The ZIP reader on our own archives, on hostile ones (bombs, lies, bad names) and on corrupt
// bytes.
#include <gtest/gtest.h>

#include <cstdint>

#include "core/error.h"
#include "core/zip_reader.h"
#include "core/zip_writer.h"

using namespace fab;

namespace {

// Overwrites a little-endian field of the first central-directory entry.
void patch_central(std::string& zip, size_t field, std::uint32_t value, int bytes) {
    size_t at = zip.find(std::string("PK\x01\x02", 4));
    ASSERT_NE(at, std::string::npos);
    for (int k = 0; k < bytes; ++k) zip[at + field + k] = char((value >> (8 * k)) & 0xFF);
}

std::string message_of(const std::string& zip, const MeshReadLimits& lim = {}) {
    try {
        ZipReader r(zip, "a.zip", lim);
        for (const ZipEntry& e : r.entries()) r.read(e);
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "a.zip");
        return e.what();
    }
    return "";
}

void put_le(std::string& out, std::uint64_t v, int bytes) {
    for (int k = 0; k < bytes; ++k) out.push_back(char((v >> (8 * k)) & 0xFF));
}

// Rewrites a one-entry archive as ZIP64 (APPNOTE 4.3.14-15, 4.5.3): saturated sizes and offset in
// the central entry with the real ones in its ZIP64 extra field, and a ZIP64 end record.
std::string as_zip64(const std::string& zip) {
    auto le = [&](size_t at, int n) {
        std::uint64_t v = 0;
        for (int k = n - 1; k >= 0; --k) v = v << 8 | static_cast<unsigned char>(zip[at + k]);
        return v;
    };
    size_t end = zip.size() - 22, cd = le(end + 16, 4);
    std::string out = zip.substr(0, cd), entry = zip.substr(cd, 46);
    std::uint64_t csize = le(cd + 20, 4), size = le(cd + 24, 4), offset = le(cd + 42, 4);
    std::string name = zip.substr(cd + 46, le(cd + 28, 2));
    for (size_t field : {20, 24, 42}) entry.replace(field, 4, "\xFF\xFF\xFF\xFF");
    entry.replace(30, 2, std::string("\x1C\0", 2));  // extra field length 28
    entry += name;
    put_le(entry, 1, 2), put_le(entry, 24, 2), put_le(entry, size, 8), put_le(entry, csize, 8);
    put_le(entry, offset, 8);
    out += entry;
    size_t rec = out.size();
    put_le(out, 0x06064b50, 4), put_le(out, 44, 8), put_le(out, 45, 2), put_le(out, 45, 2);
    put_le(out, 0, 4), put_le(out, 0, 4), put_le(out, 1, 8), put_le(out, 1, 8);
    put_le(out, entry.size(), 8), put_le(out, cd, 8);
    put_le(out, 0x07064b50, 4), put_le(out, 0, 4), put_le(out, rec, 8), put_le(out, 1, 4);
    put_le(out, 0x06054b50, 4), put_le(out, 0, 4), put_le(out, 0xFFFFFFFF, 4);
    put_le(out, 0xFFFFFFFF, 4), put_le(out, 0xFFFFFFFF, 4), put_le(out, 0, 2);
    return out;
}

}  // namespace

TEST(Zip, Zip64RecordsAndExtraFields) {
    std::string text(4000, 'q');
    std::string zip = as_zip64(make_zip({{"3D/3dmodel.model", text}}));
    ZipReader r(zip, "a.zip");
    ASSERT_EQ(r.entries().size(), 1u);
    EXPECT_EQ(r.entries()[0].size, 4000u);
    EXPECT_EQ(r.read(r.entries()[0]), text);
    std::string no_extra = zip;
    no_extra[no_extra.find(std::string("\x01\0\x18\0", 4))] = 9;  // extra field id 9: not ZIP64
    EXPECT_NE(message_of(no_extra).find("missing ZIP64 extra field"), std::string::npos);
}

TEST(Zip, StoredAndDeflatedEntriesRoundTrip) {
    std::string text(5000, 'a');
    for (size_t k = 0; k < text.size(); k += 7) text[k] = char('a' + k % 26);
    for (bool deflate : {false, true}) {
        std::string zip = make_zip({{"a/b.txt", text}, {"empty", ""}, {"c", "xyz"}}, deflate);
        ZipReader r(zip, "a.zip");
        ASSERT_EQ(r.entries().size(), 3u);
        EXPECT_EQ(r.entries()[0].method, deflate ? 8 : 0);
        EXPECT_EQ(r.entries()[2].method, 0);          // "xyz" does not shrink: stored
        EXPECT_EQ(r.read(*r.find("A/B.TXT")), text);  // OPC names: case-insensitive
        EXPECT_EQ(r.read(*r.find("/empty")), "");
        EXPECT_EQ(r.read(*r.find("c")), "xyz");
        EXPECT_EQ(r.find("d"), nullptr);
    }
}

TEST(Zip, CompressionRatioCapStopsABomb) {
    std::string zip = make_zip({{"zeros", std::string(4 << 20, '\0')}});  // deflates 1025:1
    EXPECT_LT(zip.size(), 4200u);
    EXPECT_NE(message_of(zip).find("compression ratio over 1000"), std::string::npos);
    MeshReadLimits lax;
    lax.max_ratio = 1e9;
    EXPECT_EQ(message_of(zip, lax), "");
}

TEST(Zip, InflatedBytesAndEntryCountAreCapped) {
    std::string zip = make_zip({{"a", std::string(3000, 'x')}, {"b", std::string(3000, 'y')}});
    MeshReadLimits lim;
    lim.max_ratio = 1e9;
    lim.max_inflated_bytes = 5000;  // each entry fits, both do not
    EXPECT_NE(message_of(zip, lim).find("inflates to more than 5000 bytes"), std::string::npos);
    lim.max_inflated_bytes = 1'000'000;
    lim.max_entries = 1;
    EXPECT_NE(message_of(zip, lim).find("2 entries, over the limit of 1"), std::string::npos);
}

TEST(Zip, LyingSizeIsCaught) {
    std::string zip = make_zip({{"a", std::string(3000, 'x')}});
    patch_central(zip, 24, 100, 4);  // declared uncompressed size 100, the stream gives 3000
    EXPECT_NE(message_of(zip).find("does not inflate to its declared size"), std::string::npos);
}

TEST(Zip, UnsafeAndDuplicateNamesAreRefused) {
    for (const char* name : {"../evil", "a/../../b", "/abs", "c:\\x", "dir\\file"})
        EXPECT_NE(message_of(make_zip({{name, "x"}})).find("unsafe name"), std::string::npos)
            << name;
    EXPECT_NE(message_of(make_zip({{"a", "1"}, {"A", "2"}})).find("twice"), std::string::npos);
}

TEST(Zip, CorruptArchives) {
    std::string zip = make_zip({{"a", std::string(3000, 'x') + "tail"}});
    EXPECT_NE(message_of(zip.substr(0, zip.size() - 30)).find("no end of central directory"),
              std::string::npos);
    EXPECT_NE(message_of("PK\x03\x04").find("too short"), std::string::npos);
    std::string flipped = zip;
    flipped[40] ^= 0x55;  // inside the deflate stream
    EXPECT_NE(message_of(flipped).find("corrupt ZIP archive"), std::string::npos);
    std::string bad_crc = zip;
    patch_central(bad_crc, 16, 12345, 4);
    EXPECT_NE(message_of(bad_crc).find("CRC mismatch"), std::string::npos);
    std::string bad_offset = zip;
    patch_central(bad_offset, 42, 0x7FFFFFF0, 4);
    EXPECT_NE(message_of(bad_offset).find("corrupt ZIP archive"), std::string::npos);
    std::string method = zip;
    patch_central(method, 10, 12, 2);  // bzip2
    EXPECT_NE(message_of(method).find("unsupported compression method 12"), std::string::npos);
    std::string encrypted = zip;
    patch_central(encrypted, 8, 1, 2);
    EXPECT_NE(message_of(encrypted).find("encrypted"), std::string::npos);
}

TEST(Zip, SameFilesSameBytes) {
    EXPECT_EQ(make_zip({{"a", "hello hello hello"}}), make_zip({{"a", "hello hello hello"}}));
    EXPECT_TRUE(looks_like_zip(make_zip({})));
    EXPECT_FALSE(looks_like_zip("solid x"));
}
