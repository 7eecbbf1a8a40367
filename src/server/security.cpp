#include "server/security.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <stdexcept>

namespace fab::server {

namespace fs = std::filesystem;

std::optional<std::string> sanitize_upload_name(std::string_view name) {
    size_t cut = name.find_last_of("/\\");
    if (cut != std::string_view::npos) name.remove_prefix(cut + 1);
    std::string out;
    for (char c : name) {
        bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
        out += ok ? c : '_';
    }
    out.erase(0, out.find_first_not_of('.'));
    if (out.find_first_not_of("._-") == std::string::npos) return std::nullopt;
    const size_t max_len = 100;
    if (out.size() > max_len) {
        size_t dot = out.rfind('.');
        std::string ext = dot != std::string::npos && out.size() - dot <= 10 ? out.substr(dot) : "";
        out = out.substr(0, max_len - ext.size()) + ext;
    }
    return out;
}

static bool is_prefix(const fs::path& root, const fs::path& p) {
    auto r = root.begin(), q = p.begin();
    for (; r != root.end(); ++r, ++q) {
        if (r->empty()) continue;  // trailing separator
        if (q == p.end() || *r != *q) return false;
    }
    return true;
}

std::optional<fs::path> resolve_inside(const fs::path& root, std::string_view relative) {
    if (relative.empty() || relative.find('\0') != std::string_view::npos) return std::nullopt;
    if (relative.find('\\') != std::string_view::npos) return std::nullopt;
    fs::path rel(relative);
    if (rel.is_absolute() || rel.has_root_name()) return std::nullopt;
    for (const fs::path& part : rel)
        if (part == "..") return std::nullopt;
    std::error_code ec;
    fs::path base = fs::canonical(root, ec);
    if (ec) return std::nullopt;
    fs::path full = fs::weakly_canonical(base / rel, ec);
    if (ec || !is_prefix(base, full) || full == base) return std::nullopt;
    return full;
}

std::optional<std::string> json_shape_problem(std::string_view text, size_t max_depth,
                                              size_t max_bytes) {
    if (text.size() > max_bytes)
        return "is " + std::to_string(text.size() >> 10) + " KB of JSON, more than the " +
               std::to_string(max_bytes >> 10) + " KB accepted";
    size_t depth = 0;
    bool in_string = false, escaped = false;
    for (char c : text) {
        if (in_string) {
            if (escaped) {
                escaped = false;
            } else if (c == '\\') {
                escaped = true;
            } else if (c == '"') {
                in_string = false;
            }
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                return "is nested deeper than " + std::to_string(max_depth) + " levels";
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return std::nullopt;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
    // Walk the longer length so the time does not reveal a prefix match; fold the length
    // difference into the result.
    size_t n = std::max(a.size(), b.size());
    unsigned char diff = a.size() == b.size() ? 0 : 1;
    for (size_t i = 0; i < n; ++i) {
        unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
        unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
        diff |= x ^ y;
    }
    return diff == 0;
}

std::string random_hex(size_t n_bytes) {
    std::ifstream in("/dev/urandom", std::ios::binary);
    std::string bytes(n_bytes, '\0');
    if (!in.read(bytes.data(), static_cast<std::streamsize>(n_bytes)))
        throw std::runtime_error("cannot read /dev/urandom");
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (unsigned char c : bytes) {
        out += digits[c >> 4];
        out += digits[c & 15];
    }
    return out;
}

static std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool is_loopback_address(const std::string& host) {
    std::string h = lower(host);
    return h == "localhost" || h == "::1" || h == "[::1]" || h.rfind("127.", 0) == 0;
}

bool is_wildcard_address(const std::string& host) {
    return host == "0.0.0.0" || host == "::" || host == "[::]";
}

HostPolicy::HostPolicy(std::string bound_host, int port) : bound_(lower(bound_host)), port_(port) {}

// Splits "name:port" / "[v6]:port" into name and port: -1 when absent, -2 when malformed.
static std::pair<std::string, int> split_host_port(const std::string& value) {
    std::string v = lower(value);
    std::string name = v, digits;
    bool has_port = false;
    if (!v.empty() && v[0] == '[') {
        size_t close = v.find(']');
        if (close == std::string::npos) return {"", -2};
        name = v.substr(0, close + 1);
        std::string rest = v.substr(close + 1);
        if (!rest.empty()) {
            if (rest[0] != ':') return {"", -2};
            digits = rest.substr(1);
            has_port = true;
        }
    } else {
        size_t colons = std::count(v.begin(), v.end(), ':');
        if (colons > 1) return {"", -2};
        if (colons == 1) {
            size_t colon = v.find(':');
            name = v.substr(0, colon);
            digits = v.substr(colon + 1);
            has_port = true;
        }
    }
    if (!has_port) return {name, -1};
    if (digits.empty() || digits.size() > 5 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return {"", -2};
    return {name, std::stoi(digits)};
}

bool HostPolicy::host_allowed(const std::string& host_header) const {
    if (host_header.empty()) return false;
    auto [name, port] = split_host_port(host_header);
    if (port == -2 || name.empty()) return false;
    int effective = port == -1 ? 80 : port;
    if (is_wildcard_address(bound_)) return true;
    if (effective != port_) return false;
    if (is_loopback_address(bound_)) return is_loopback_address(name);
    return name == bound_ || name == "[" + bound_ + "]";
}

bool HostPolicy::origin_allowed(const std::string& origin_header) const {
    if (origin_header.empty()) return true;
    const std::string scheme = "http://";
    std::string o = lower(origin_header);
    if (o.rfind(scheme, 0) != 0) return false;
    std::string rest = o.substr(scheme.size());
    if (rest.empty() || rest.find('/') != std::string::npos) return false;
    return host_allowed(rest);
}

}  // namespace fab::server
