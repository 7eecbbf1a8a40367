// The checks that keep `fabsynth serve` from becoming a hole in a maker's network (DESIGN.md
// "The local server"): upload names and download paths confined to the work dir, secrets compared
// in constant time, Host/Origin checked against the bound address (DNS rebinding).
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace fab::server {

// A safe file name from a client-supplied upload name: the last path component only (after '/'
// or '\\'), characters outside [A-Za-z0-9._-] replaced by '_', no leading dots, at most 100
// characters, extension kept. Empty result (e.g. "..", "", "///") → std::nullopt.
std::optional<std::string> sanitize_upload_name(std::string_view name);

// `root / relative` when it stays inside root once symlinks and ".." are resolved, and the
// relative part is not absolute; otherwise std::nullopt. root must exist.
std::optional<std::filesystem::path> resolve_inside(const std::filesystem::path& root,
                                                    std::string_view relative);

// Why a client's JSON text must not be parsed: larger than max_bytes, or arrays/objects nested
// deeper than max_depth (a recursive parse or dump of 100 000 levels overflows the stack, and
// indented output grows with the square of the depth). std::nullopt when it may be parsed.
// Scans the text once without parsing (strings and escapes skipped).
std::optional<std::string> json_shape_problem(std::string_view text, size_t max_depth,
                                              size_t max_bytes);

// Compares two secrets in time that depends only on their lengths, not on where they differ.
bool constant_time_equal(std::string_view a, std::string_view b);

// n random bytes from the OS as 2n lowercase hex digits (tokens, job ids).
std::string random_hex(size_t n_bytes);

bool is_loopback_address(const std::string& host);  // 127.x.x.x, ::1, localhost
bool is_wildcard_address(const std::string& host);  // 0.0.0.0, ::

// Which Host and Origin headers a server bound to (host, port) accepts. On a loopback bind only
// the loopback names with the bound port; on a specific address only that address; on a wildcard
// bind any host (a token is mandatory there, so a rebinding page cannot authenticate).
class HostPolicy {
  public:
    HostPolicy(std::string bound_host, int port);
    bool host_allowed(const std::string& host_header) const;
    // An absent Origin (non-browser clients, same-origin GET) is allowed; a present one must be
    // http://<an allowed host>.
    bool origin_allowed(const std::string& origin_header) const;

  private:
    std::string bound_;
    int port_;
};

}  // namespace fab::server
