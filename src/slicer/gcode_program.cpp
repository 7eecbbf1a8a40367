#include "slicer/gcode_program.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/huge_pages.h"

namespace fab::slicer {

double parse_duration(const std::string& s) {
    double total = 0;
    bool any = false;
    size_t k = 0;
    while (k < s.size()) {
        while (k < s.size() && std::isspace((unsigned char)s[k])) ++k;
        if (k >= s.size()) break;
        char* end = nullptr;
        double v = std::strtod(s.c_str() + k, &end);
        size_t used = size_t(end - (s.c_str() + k));
        if (used == 0) return any ? total : -1;
        k += used;
        if (k >= s.size()) return -1;
        char u = s[k++];
        double mult = u == 'd' ? 86400 : u == 'h' ? 3600 : u == 'm' ? 60 : u == 's' ? 1 : -1;
        if (mult < 0) return -1;
        total += v * mult;
        any = true;
    }
    return any ? total : -1;
}

namespace {

// ASCII upper case (std::toupper in the "C" locale, inline).
char upper(char c) {
    return c >= 'a' && c <= 'z' ? char(c - 'a' + 'A') : c;
}

// The number at line[k]: std::from_chars where it reads what strtod would (a plain decimal,
// correctly rounded by both), strtod on a terminated copy otherwise (leading blanks or '+', hex,
// out of range).
bool word_value(std::string_view line, size_t k, double& v) {
    if (k >= line.size()) return false;
    const char c0 = line[k];
    if ((c0 >= '0' && c0 <= '9') || c0 == '-' || c0 == '.') {
        const char* end = line.data() + line.size();
        const auto [p, ec] = std::from_chars(line.data() + k, end, v);
        if (ec == std::errc() && (p == end || (*p != 'x' && *p != 'X'))) return std::isfinite(v);
        if (ec == std::errc::invalid_argument) return false;
    }
    char buf[64];  // strtod needs a terminated string: the word is copied (a number is short)
    const size_t n = std::min(line.size() - k, sizeof buf - 1);
    line.copy(buf, n, k);
    buf[n] = 0;
    char* end = nullptr;
    v = std::strtod(buf, &end);
    return end != buf && std::isfinite(v);
}

}  // namespace

GcodeProgram parse_gcode(const std::string& text, const std::string& name) {
    GcodeProgram prog;
    double x = 0, y = 0, z = 0, e = 0, f = 3000;  // f in mm/min
    bool abs_xyz = true, abs_e = true;
    bool x_known = false, y_known = false;  // reset by G28 homing
    int tool = 0, layer = -1;
    double layer_z = -1e9, width = 0;
    std::string type;
    prog.filament_mm.assign(1, 0.0);
    prog.segments.reserve(size_t(std::count(text.begin(), text.end(), '\n')) + 1);
    advise_huge_pages(prog.segments.data(), prog.segments.capacity() * sizeof(GcodeSegment));
    size_t pos = 0;
    long line_no = 0;
    while (pos < text.size()) {
        size_t eol = text.find('\n', pos);
        if (eol == std::string::npos) eol = text.size();
        std::string_view line(text.data() + pos, eol - pos);
        pos = eol + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        std::string_view comment;
        size_t sc = line.find(';');
        if (sc != std::string_view::npos) {
            comment = line.substr(sc + 1);
            line = line.substr(0, sc);
        }
        if (!comment.empty()) {
            double v = 0;
            if (comment.rfind("TYPE:", 0) == 0)
                type = std::string(comment.substr(5));
            else if (comment.rfind("WIDTH:", 0) == 0)
                width = word_value(comment, 6, v) ? v : 0;
            const std::string_view key = " estimated printing time (normal mode) = ";
            if (comment.rfind(key, 0) == 0)
                prog.footer_time_s = parse_duration(std::string(comment.substr(key.size())));
            if (comment.rfind("TIME:", 0) == 0 && prog.footer_time_s < 0 &&
                word_value(comment, 5, v))  // CuraEngine header
                prog.footer_time_s = v;
        }
        size_t k = 0;
        while (k < line.size() && std::isspace((unsigned char)line[k])) ++k;
        if (k >= line.size()) continue;
        const char cmd = upper(line[k]);
        double code = 0;
        if (!word_value(line, k + 1, code)) {
            if (cmd == 'T' || cmd == 'G' || cmd == 'M')
                throw InputError(name, "line " + std::to_string(line_no) + ": bad command number");
            continue;
        }
        if (cmd == 'T') {
            int t = int(code);
            if (t < 0 || t > 63)
                throw InputError(name, "line " + std::to_string(line_no) + ": bad tool");
            if (t != tool) ++prog.tool_changes;
            tool = t;
            if (int(prog.filament_mm.size()) <= tool) prog.filament_mm.resize(tool + 1, 0.0);
            continue;
        }
        if (cmd == 'M') {
            if (code == 82) abs_e = true;
            if (code == 83) abs_e = false;
            continue;
        }
        if (cmd != 'G') continue;
        const int g = int(code);
        // Words of the command.
        bool hx = false, hy = false, hz = false, he = false, hf = false;
        double vx = 0, vy = 0, vz = 0, ve = 0, vf = 0;
        for (size_t q = k + 1; q < line.size(); ++q) {
            char c = upper(line[q]);
            if (c != 'X' && c != 'Y' && c != 'Z' && c != 'E' && c != 'F') continue;
            double v;
            if (!word_value(line, q + 1, v))
                throw InputError(name,
                                 "line " + std::to_string(line_no) + ": bad number after " + c);
            if (c == 'X') hx = true, vx = v;
            if (c == 'Y') hy = true, vy = v;
            if (c == 'Z') hz = true, vz = v;
            if (c == 'E') he = true, ve = v;
            if (c == 'F') hf = true, vf = v;
        }
        if (g == 90)
            abs_xyz = true, abs_e = true;
        else if (g == 91)
            abs_xyz = false, abs_e = false;
        else if (g == 92) {
            if (he) e = ve;
            if (hx) x = vx;
            if (hy) y = vy;
            if (hz) z = vz;
        } else if (g == 28) {
            x = y = 0;
            x_known = y_known = false;
        } else if (g == 0 || g == 1 || g == 2 || g == 3) {
            ++prog.moves;
            if (hf && vf > 0) f = vf;
            double nx = hx ? (abs_xyz ? vx : x + vx) : x;
            double ny = hy ? (abs_xyz ? vy : y + vy) : y;
            double nz = hz ? (abs_xyz ? vz : z + vz) : z;
            // Beyond a kilometre no printer moves; 1e308 overflowed the layer keys (issue 19, row
            // 21).
            if (!(std::abs(nx) <= 1e6 && std::abs(ny) <= 1e6 && std::abs(nz) <= 1e6))
                throw InputError(name,
                                 "line " + std::to_string(line_no) + ": coordinate beyond 1e6 mm");
            double de = he ? (abs_e ? ve - e : ve) : 0;
            if (he) e = abs_e ? ve : e + ve;
            prog.filament_mm[tool] += de;
            const bool moves = nx != x || ny != y;
            x_known = x_known || hx;
            y_known = y_known || hy;
            if (x_known && y_known && (hx || hy)) prog.visited.add({nx, ny});
            const bool extrudes = de > 1e-9 && moves;
            if (extrudes && std::fabs(nz - layer_z) > 1e-4) {
                ++layer;
                layer_z = nz;
            }
            if (moves) {
                GcodeSegment s;
                s.from = {x, y};
                s.to = {nx, ny};
                s.z = nz;
                s.layer = std::max(layer, 0);
                s.tool = tool;
                s.extrude = extrudes;
                s.e = extrudes ? de : 0;
                s.feedrate = f / 60;
                s.width = width;
                s.type = type;
                prog.segments.push_back(std::move(s));
            }
            x = nx, y = ny, z = nz;
        }
    }
    prog.layers = layer + 1;
    return prog;
}

GcodeProgram read_gcode_file(const std::string& path) {
    return parse_gcode(read_file(path), path);
}

}  // namespace fab::slicer
