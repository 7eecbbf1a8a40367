#include "slicer/gcode_program.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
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
// out of range). `length`, when given, gets the characters it took (also when not finite).
bool word_value(std::string_view line, size_t k, double& v, size_t* length = nullptr) {
    if (length) *length = 0;
    if (k >= line.size()) return false;
    const char c0 = line[k];
    if ((c0 >= '0' && c0 <= '9') || c0 == '-' || c0 == '.') {
        const char* end = line.data() + line.size();
        const auto [p, ec] = std::from_chars(line.data() + k, end, v);
        if (ec == std::errc() && (p == end || (*p != 'x' && *p != 'X'))) {
            if (length) *length = size_t(p - (line.data() + k));
            return std::isfinite(v);
        }
        if (ec == std::errc::invalid_argument) return false;
    }
    char buf[64];  // strtod needs a terminated string: the word is copied (a number is short)
    const size_t n = std::min(line.size() - k, sizeof buf - 1);
    line.copy(buf, n, k);
    buf[n] = 0;
    char* end = nullptr;
    v = std::strtod(buf, &end);
    if (length) *length = size_t(end - buf);
    return end != buf && std::isfinite(v);
}

// What the parser knows between lines: position, modes, tool, layer and the last comments.
struct ParseState {
    double x = 0, y = 0, z = 0, e = 0, f = 3000;  // f in mm/min
    bool abs_xyz = true, abs_e = true;
    bool x_known = false, y_known = false;  // reset by G28 homing
    int tool = 0, layer = -1;
    double layer_z = -1e9, width = 0;
    std::string type;
};

using Words = AxisWords;

[[noreturn]] void fail_at(const std::string& name, long line_no, const std::string& what) {
    throw InputError(name, "line " + std::to_string(line_no) + ": " + what);
}

void read_comment(std::string_view comment, ParseState& st, GcodeProgram& prog) {
    double v = 0;
    if (comment.rfind("TYPE:", 0) == 0)
        st.type = std::string(comment.substr(5));
    else if (comment.rfind("WIDTH:", 0) == 0)
        st.width = word_value(comment, 6, v) ? v : 0;
    const std::string_view key = " estimated printing time (normal mode) = ";
    if (comment.rfind(key, 0) == 0)
        prog.footer_time_s = parse_duration(std::string(comment.substr(key.size())));
    if (comment.rfind("TIME:", 0) == 0 && prog.footer_time_s < 0 &&
        word_value(comment, 5, v))  // CuraEngine header
        prog.footer_time_s = v;
}

Words read_words(std::string_view line, size_t from, const std::string& name, long line_no) {
    const Words w = read_axis_words(line, from);
    if (w.bad) fail_at(name, line_no, std::string("bad number after ") + w.bad);
    return w;
}

// G0-G3: the new position, the filament it feeds, and a segment when the head moves.
void apply_move(const Words& w, ParseState& st, GcodeProgram& prog, const std::string& name,
                long line_no) {
    ++prog.moves;
    auto axis = [&](int a, double cur) {
        return w.has[a] ? (st.abs_xyz ? w.value[a] : cur + w.value[a]) : cur;
    };
    if (w.has[Words::F] && w.value[Words::F] > 0) st.f = w.value[Words::F];
    const double nx = axis(Words::X, st.x), ny = axis(Words::Y, st.y), nz = axis(Words::Z, st.z);
    // Beyond a kilometre no printer moves; 1e308 overflowed the layer keys (issue 19, row 21).
    if (!(std::abs(nx) <= 1e6 && std::abs(ny) <= 1e6 && std::abs(nz) <= 1e6))
        fail_at(name, line_no, "coordinate beyond 1e6 mm");
    const bool he = w.has[Words::E];
    const double ve = w.value[Words::E];
    const double de = he ? (st.abs_e ? ve - st.e : ve) : 0;
    if (he) st.e = st.abs_e ? ve : st.e + ve;
    prog.filament_mm[size_t(st.tool)] += de;
    const bool moves = nx != st.x || ny != st.y;
    st.x_known = st.x_known || w.has[Words::X];
    st.y_known = st.y_known || w.has[Words::Y];
    if (st.x_known && st.y_known && (w.has[Words::X] || w.has[Words::Y]))
        prog.visited.add({nx, ny});
    const bool extrudes = de > 1e-9 && moves;
    if (extrudes && std::fabs(nz - st.layer_z) > 1e-4) {
        ++st.layer;
        st.layer_z = nz;
    }
    if (moves) {
        GcodeSegment s;
        s.from = {st.x, st.y};
        s.to = {nx, ny};
        s.z = nz;
        s.layer = std::max(st.layer, 0);
        s.tool = st.tool;
        s.extrude = extrudes;
        s.e = extrudes ? de : 0;
        s.feedrate = st.f / 60;
        s.width = st.width;
        s.type = st.type;
        prog.segments.push_back(std::move(s));
    }
    st.x = nx, st.y = ny, st.z = nz;
}

void apply_g(int g, const Words& w, ParseState& st, GcodeProgram& prog, const std::string& name,
             long line_no) {
    if (g == 90) {
        st.abs_xyz = st.abs_e = true;
    } else if (g == 91) {
        st.abs_xyz = st.abs_e = false;
    } else if (g == 92) {
        if (w.has[Words::E]) st.e = w.value[Words::E];
        if (w.has[Words::X]) st.x = w.value[Words::X];
        if (w.has[Words::Y]) st.y = w.value[Words::Y];
        if (w.has[Words::Z]) st.z = w.value[Words::Z];
    } else if (g == 28) {
        st.x = st.y = 0;
        st.x_known = st.y_known = false;
    } else if (g == 0 || g == 1 || g == 2 || g == 3) {
        apply_move(w, st, prog, name, line_no);
    }
}

// One line without its comment: T, M82/M83 and G commands; other lines are skipped.
void read_command(std::string_view line, ParseState& st, GcodeProgram& prog,
                  const std::string& name, long line_no) {
    size_t k = 0;
    while (k < line.size() && std::isspace((unsigned char)line[k])) ++k;
    if (k >= line.size()) return;
    const char cmd = upper(line[k]);
    double code = 0;
    if (!word_value(line, k + 1, code)) {
        if (cmd == 'T' || cmd == 'G' || cmd == 'M') fail_at(name, line_no, "bad command number");
        return;
    }
    if (cmd == 'T') {
        int t = int(code);
        if (t < 0 || t > 63) fail_at(name, line_no, "bad tool");
        if (t != st.tool) ++prog.tool_changes;
        st.tool = t;
        if (int(prog.filament_mm.size()) <= t) prog.filament_mm.resize(size_t(t) + 1, 0.0);
    } else if (cmd == 'M') {
        if (code == 82) st.abs_e = true;
        if (code == 83) st.abs_e = false;
    } else if (cmd == 'G') {
        apply_g(int(code), read_words(line, k + 1, name, line_no), st, prog, name, line_no);
    }
}

}  // namespace

AxisWords read_axis_words(std::string_view line, size_t from) {
    static constexpr char kLetters[] = "XYZEF";
    AxisWords w;
    for (size_t q = from; q < line.size(); ++q) {
        const char c = upper(line[q]);
        const char* at = std::char_traits<char>::find(kLetters, 5, c);
        if (!at) continue;
        const auto a = size_t(at - kLetters);
        double v = 0;
        size_t length = 0;
        w.has[a] = true;
        w.number[a] = word_value(line, q + 1, v, &length);
        w.value[a] = w.number[a] ? v : 0;
        if (!w.number[a] && !w.bad) w.bad = c;
        q += length;  // the exponent of "X1e2" is not an E word
    }
    return w;
}

GcodeProgram parse_gcode(const std::string& text, const std::string& name) {
    GcodeProgram prog;
    ParseState st;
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
        size_t sc = line.find(';');
        if (sc != std::string_view::npos) {
            if (sc + 1 < line.size()) read_comment(line.substr(sc + 1), st, prog);
            line = line.substr(0, sc);
        }
        read_command(line, st, prog, name, line_no);
    }
    prog.layers = st.layer + 1;
    return prog;
}

GcodeProgram read_gcode_file(const std::string& path) {
    return parse_gcode(read_file(path), path);
}

}  // namespace fab::slicer
