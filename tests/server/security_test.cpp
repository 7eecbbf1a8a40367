#include "server/security.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace fab::server;
namespace fs = std::filesystem;

TEST(SanitizeUploadName, KeepsOrdinaryNames) {
    EXPECT_EQ(sanitize_upload_name("cube_a.stl"), "cube_a.stl");
    EXPECT_EQ(sanitize_upload_name("Part-2.v1.3mf"), "Part-2.v1.3mf");
}

TEST(SanitizeUploadName, DropsDirectoriesAndTraversal) {
    EXPECT_EQ(sanitize_upload_name("../../etc/passwd"), "passwd");
    EXPECT_EQ(sanitize_upload_name("..\\..\\windows\\win.ini"), "win.ini");
    EXPECT_EQ(sanitize_upload_name("/abs/path/x.stl"), "x.stl");
    EXPECT_EQ(sanitize_upload_name("..."), std::nullopt);
    EXPECT_EQ(sanitize_upload_name(".."), std::nullopt);
    EXPECT_EQ(sanitize_upload_name(""), std::nullopt);
    EXPECT_EQ(sanitize_upload_name("dir/"), std::nullopt);
}

TEST(SanitizeUploadName, ReplacesOddCharactersAndHiddenDots) {
    EXPECT_EQ(sanitize_upload_name(".bashrc"), "bashrc");
    EXPECT_EQ(sanitize_upload_name("a b;rm -rf.stl"), "a_b_rm_-rf.stl");
    EXPECT_EQ(sanitize_upload_name(std::string("nul\0byte.stl", 12)), "nul_byte.stl");
    EXPECT_EQ(sanitize_upload_name("caf\xc3\xa9.obj"), "caf__.obj");
}

TEST(SanitizeUploadName, CapsLengthKeepingExtension) {
    auto s = sanitize_upload_name(std::string(300, 'x') + ".gcode");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->size(), 100u);
    EXPECT_EQ(s->substr(94), ".gcode");
}

class ResolveInside : public ::testing::Test {
  protected:
    void SetUp() override {
        root = fs::temp_directory_path() / ("fab_resolve_" + random_hex(4));
        fs::create_directories(root / "out/sub");
        std::ofstream(root / "out/a.txt") << "a";
        std::ofstream(root / "secret.txt") << "s";
        fs::create_symlink(root / "secret.txt", root / "out/link.txt");
    }
    void TearDown() override { fs::remove_all(root); }
    fs::path root;
};

TEST_F(ResolveInside, AcceptsPathsBelowRoot) {
    auto p = resolve_inside(root / "out", "a.txt");
    ASSERT_TRUE(p);
    EXPECT_EQ(*p, fs::canonical(root / "out/a.txt"));
    EXPECT_TRUE(resolve_inside(root / "out", "sub/new.png"));
}

TEST_F(ResolveInside, RejectsEscapes) {
    EXPECT_FALSE(resolve_inside(root / "out", "../secret.txt"));
    EXPECT_FALSE(resolve_inside(root / "out", "sub/../../secret.txt"));
    EXPECT_FALSE(resolve_inside(root / "out", (root / "secret.txt").string()));
    EXPECT_FALSE(resolve_inside(root / "out", "link.txt"));  // symlink pointing outside
    EXPECT_FALSE(resolve_inside(root / "out", "..\\secret.txt"));
    EXPECT_FALSE(resolve_inside(root / "out", ""));
    EXPECT_FALSE(resolve_inside(root / "out", "."));
    EXPECT_FALSE(resolve_inside(root / "out", std::string("a.txt\0x", 7)));
}

TEST_F(ResolveInside, SiblingWithSamePrefixIsOutside) {
    fs::create_directories(root / "outside");
    std::ofstream(root / "outside/f") << "f";
    EXPECT_FALSE(resolve_inside(root / "out", "../outside/f"));
    fs::create_symlink(root / "outside", root / "out/l2");
    EXPECT_FALSE(resolve_inside(root / "out", "l2/f"));
}

TEST(ConstantTimeEqual, ComparesExactly) {
    EXPECT_TRUE(constant_time_equal("secret-token", "secret-token"));
    EXPECT_FALSE(constant_time_equal("secret-token", "secret-tokex"));
    EXPECT_FALSE(constant_time_equal("secret-token", "secret-token2"));
    EXPECT_FALSE(constant_time_equal("secret-token", "secret"));
    EXPECT_FALSE(constant_time_equal("", "x"));
    EXPECT_TRUE(constant_time_equal("", ""));
    EXPECT_FALSE(constant_time_equal(std::string("a\0b", 3), std::string("a\0c", 3)));
    EXPECT_FALSE(constant_time_equal(std::string("ab\0", 3), "ab"));  // NUL padding is not equality
}

TEST(RandomHex, HasRequestedLengthAndDiffers) {
    std::string a = random_hex(8), b = random_hex(8);
    EXPECT_EQ(a.size(), 16u);
    EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
    EXPECT_NE(a, b);
}

TEST(HostPolicy, LoopbackBindAcceptsOnlyLoopbackNamesOnItsPort) {
    HostPolicy p("127.0.0.1", 8080);
    EXPECT_TRUE(p.host_allowed("127.0.0.1:8080"));
    EXPECT_TRUE(p.host_allowed("localhost:8080"));
    EXPECT_TRUE(p.host_allowed("LOCALHOST:8080"));
    EXPECT_TRUE(p.host_allowed("[::1]:8080"));
    EXPECT_FALSE(p.host_allowed("evil.example:8080"));  // DNS rebinding
    EXPECT_FALSE(p.host_allowed("127.0.0.1:8081"));
    EXPECT_FALSE(p.host_allowed("127.0.0.1"));  // implies port 80
    EXPECT_FALSE(p.host_allowed(""));
    EXPECT_FALSE(p.host_allowed("127.0.0.1:80x"));
    EXPECT_FALSE(p.host_allowed("localhost.evil.example:8080"));
}

TEST(HostPolicy, SpecificAddressAndWildcard) {
    HostPolicy lan("192.168.1.20", 9000);
    EXPECT_TRUE(lan.host_allowed("192.168.1.20:9000"));
    EXPECT_FALSE(lan.host_allowed("localhost:9000"));
    EXPECT_FALSE(lan.host_allowed("attacker.example:9000"));
    HostPolicy any("0.0.0.0", 9000);
    EXPECT_TRUE(any.host_allowed("printer-pc.local:9000"));
    EXPECT_FALSE(any.host_allowed("a:b:c"));
}

TEST(HostPolicy, OriginMustBeTheServerItself) {
    HostPolicy p("127.0.0.1", 8080);
    EXPECT_TRUE(p.origin_allowed(""));
    EXPECT_TRUE(p.origin_allowed("http://127.0.0.1:8080"));
    EXPECT_TRUE(p.origin_allowed("http://localhost:8080"));
    EXPECT_FALSE(p.origin_allowed("http://evil.example"));
    EXPECT_FALSE(p.origin_allowed("http://evil.example:8080"));
    EXPECT_FALSE(p.origin_allowed("https://127.0.0.1:8080"));
    EXPECT_FALSE(p.origin_allowed("null"));
    EXPECT_FALSE(p.origin_allowed("http://127.0.0.1:8080/path"));
}

TEST(IsLoopbackAddress, Classifies) {
    EXPECT_TRUE(is_loopback_address("127.0.0.1"));
    EXPECT_TRUE(is_loopback_address("127.1.2.3"));
    EXPECT_TRUE(is_loopback_address("::1"));
    EXPECT_FALSE(is_loopback_address("0.0.0.0"));
    EXPECT_FALSE(is_loopback_address("192.168.0.1"));
    EXPECT_TRUE(is_wildcard_address("0.0.0.0"));
}
