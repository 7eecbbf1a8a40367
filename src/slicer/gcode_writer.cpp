#include "slicer/gcode_writer.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "slicer/flow.h"
#include "slicer/gcode_program.h"
#include "slicer/time_estimate.h"

namespace fab::slicer {

namespace {

// Fixed-point text with trailing zeros (and the leading zero) removed: 0.350 -> ".35".
void append_number(std::string& out, double v, int decimals) {
    static const long long pow10[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
    long long scale = pow10[decimals];
    long long n = std::llround(v * double(scale));
    if (n < 0) {
        out += '-';
        n = -n;
    }
    long long ip = n / scale, fp = n % scale;
    if (ip != 0 || fp == 0) out += std::to_string(ip);
    if (fp != 0) {
        char buf[8];
        int d = decimals;
        while (fp % 10 == 0) fp /= 10, --d;
        std::snprintf(buf, sizeof buf, "%0*lld", d, fp);
        out += '.';
        out += buf;
    }
}

std::string number(double v, int decimals) {
    std::string s;
    append_number(s, v, decimals);
    return s;
}

// Comment values keep the leading zero (";Z:0.35"), as PrusaSlicer writes them.
std::string comment_number(double v, int decimals) {
    std::string s = number(v, decimals);
    if (s[0] == '.') s = "0" + s;
    if (s.rfind("-.", 0) == 0) s = "-0" + s.substr(1);
    return s;
}

std::string now_text() {
    std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d at %H:%M:%S UTC", &tm);
    return buf;
}

double role_speed(const PrintSettings& s, const ExtrusionPath& e, bool first_layer) {
    double v = e.speed;
    if (v <= 0) {
        switch (e.role) {
            case Role::ExternalPerimeter:
                v = s.external_perimeter_speed.of(s.perimeter_speed);
                if (e.closed && perimeter(e.polyline) <= 2 * kPi * 6.5)
                    v = s.small_perimeter_speed.of(s.perimeter_speed);
                break;
            case Role::Perimeter:
                v = s.perimeter_speed;
                if (e.closed && perimeter(e.polyline) <= 2 * kPi * 6.5)
                    v = s.small_perimeter_speed.of(s.perimeter_speed);
                break;
            case Role::InternalInfill:
                v = s.infill_speed;
                break;
            case Role::SolidInfill:
                v = s.solid_infill_speed.of(s.infill_speed);
                break;
            case Role::TopSolidInfill:
                v = s.top_solid_infill_speed.of(s.solid_infill_speed.of(s.infill_speed));
                break;
            case Role::BridgeInfill:
            case Role::OverhangPerimeter:  // PrusaSlicer 2.5 GCode::_extrude: bridge_speed
                v = s.bridge_speed;
                break;
            case Role::GapFill:
                v = s.gap_fill_speed;
                break;
            case Role::SkirtBrim:
            case Role::SupportMaterial:
                v = s.support_material_speed;
                break;
            case Role::SupportMaterialInterface:
                v = s.support_material_interface_speed.of(s.support_material_speed);
                break;
            default:
                v = s.perimeter_speed;
                break;
        }
    }
    if (first_layer && s.first_layer_speed.value > 0) v = s.first_layer_speed.of(v);
    return std::max(v, 0.1);
}

// A motion line of custom G-code: G0/G1, G28, G92 with their X Y Z E F words.
struct Motion {
    enum Kind { Other, Move, Home, SetPosition } kind = Other;
    bool has[5] = {false, false, false, false, false};  // X Y Z E F
    double value[5] = {0, 0, 0, 0, 0};
};

Motion parse_motion(const std::string& line) {
    Motion m;
    const std::string_view code = std::string_view(line).substr(0, line.find(';'));
    size_t at = 0;
    while (at < code.size() && std::isspace(static_cast<unsigned char>(code[at]))) ++at;
    size_t word_end = at;
    while (word_end < code.size() && !std::isspace(static_cast<unsigned char>(code[word_end])))
        ++word_end;
    const std::string_view w = code.substr(at, word_end - at);
    if (w == "G0" || w == "G1" || w == "G00" || w == "G01")
        m.kind = Motion::Move;
    else if (w == "G28")
        m.kind = Motion::Home;
    else if (w == "G92")
        m.kind = Motion::SetPosition;
    else
        return m;
    const AxisWords words = read_axis_words(code, word_end);
    for (int a = 0; a < 5; ++a) {
        // a value the machine could not reach (1e400, 1e300) is left out, not timed
        const bool number = words.number[a] && std::abs(words.value[a]) < 1e6;
        // "G28 X" names X without a value
        if (!words.has[a] || (!number && m.kind != Motion::Home)) continue;
        m.has[a] = true;
        m.value[a] = number ? words.value[a] : 0;
    }
    return m;
}

class Writer {
  public:
    Writer(const PrintSettings& s, int tools)
        : s_(s), retracted_(size_t(tools), 0), filament_(size_t(tools), 0) {
        no_e_ = s.gcode_flavor == GcodeFlavor::NoExtrusion;
        relative_e_ = s.use_relative_e_distances;
    }

    std::string out;
    std::vector<Move> moves;
    double travel_mm = 0;
    const std::vector<double>& filament() const { return filament_; }

    // Custom G-code (start, end, layer change, tool change), written as given. Its moves join the
    // time estimate as PrusaSlicer 2.5's GCodeProcessor reads them: G0/G1 at the last F, G28 a
    // move to 0 on the axes it names (X, Y and Z when it names none), from the origin while the
    // head's place is unknown. The end G-code's "G28 X0" at the last extrusion's feed rate is
    // seconds on a small print.
    void custom(const std::string& text) {
        out += text;
        if (!text.empty() && text.back() != '\n') out += '\n';
        size_t at = 0;
        while (at < text.size()) {
            size_t end = text.find('\n', at);
            if (end == std::string::npos) end = text.size();
            custom_line(parse_motion(text.substr(at, end - at)));
            at = end + 1;
        }
    }
    void set_tool(int t) { tool_ = t; }
    int tool() const { return tool_; }

    Vec2 machine(Vec2 p) const {
        if (s_.tool_offset_mode == ToolOffsetMode::Firmware || tool_ < 0) return p;
        Vec2 o = per_extruder(s_.extruder_offset, tool_);
        return p - o;
    }

    void move_z(double z) {
        z_ = z;
        double zz = z + s_.z_offset;
        out += "G1 Z";
        append_number(out, zz, 3);
        feed_line(s_.travel_speed_z > 0 ? s_.travel_speed_z : s_.travel_speed, true);
        moves.push_back({{0, 0, zz - machine_z_},
                         0,
                         s_.travel_speed_z > 0 ? s_.travel_speed_z : s_.travel_speed,
                         false});
        machine_z_ = zz;
    }

    void retract(double length) {
        if (tool_ < 0 || length <= 0) return;
        double& r = retracted_[size_t(tool_)];
        double extra = length - r;
        if (extra <= 1e-9) return;
        double speed = per_extruder(s_.retract_speed, tool_);
        if (!no_e_) {
            e_ -= extra;
            out += "G1 E";
            append_number(out, relative_e_ ? -extra : e_, 5);
            feed_line(speed, true);
            if (!relative_e_) {
                out += "G92 E0\n";
                e_ = 0;
            }
        }
        moves.push_back({{0, 0, 0}, -extra, speed, false});
        r = length;
        double lift = per_extruder(s_.retract_lift, tool_);
        if (lift > 0 && !lifted_) {
            lifted_ = true;
            out += "G1 Z";
            append_number(out, z_ + s_.z_offset + lift, 3);
            feed_line(s_.travel_speed, true);
            moves.push_back({{0, 0, lift}, 0, s_.travel_speed, false});
            machine_z_ += lift;
        }
    }

    void unretract() {
        if (tool_ < 0) return;
        if (lifted_) {
            lifted_ = false;
            out += "G1 Z";
            append_number(out, z_ + s_.z_offset, 3);
            feed_line(s_.travel_speed, true);
            moves.push_back({{0, 0, z_ + s_.z_offset - machine_z_}, 0, s_.travel_speed, false});
            machine_z_ = z_ + s_.z_offset;
        }
        double& r = retracted_[size_t(tool_)];
        if (r <= 0) return;
        double amount = r + per_extruder(s_.retract_restart_extra, tool_);
        filament_[size_t(tool_)] += amount - r;
        double speed = per_extruder(s_.deretract_speed, tool_);
        if (speed <= 0) speed = per_extruder(s_.retract_speed, tool_);
        if (!no_e_) {
            e_ += amount;
            out += "G1 E";
            append_number(out, relative_e_ ? amount : e_, 5);
            feed_line(speed, true);
        }
        moves.push_back({{0, 0, 0}, amount, speed, false});
        r = 0;
    }

    void travel_to(Vec2 p) {
        Vec2 m = machine(p);
        double d = has_pos_ ? distance(m, pos_) : 1e9;
        if (has_pos_ && d < 1e-4) return;
        if (d > per_extruder(s_.retract_before_travel, tool_))
            retract(per_extruder(s_.retract_length, tool_));
        out += "G1 X";
        append_number(out, m.x, 3);
        out += " Y";
        append_number(out, m.y, 3);
        feed_line(s_.travel_speed, true);
        Vec2 from = has_pos_ ? pos_ : home_;
        moves.push_back({{m.x - from.x, m.y - from.y, 0}, 0, s_.travel_speed, false});
        if (has_pos_) travel_mm += d;
        pos_ = m;
        has_pos_ = true;
    }

    // A planned travel (Clean Color): one retraction when long, then straight moves.
    void travel_along(const ExtrusionPath& e) {
        double len = 0;
        Vec2 at = pos_;
        for (const Vec2& p : e.polyline) {
            Vec2 m = machine(p);
            if (has_pos_) len += distance(at, m);
            at = m;
        }
        if (len > per_extruder(s_.retract_before_travel, tool_))
            retract(per_extruder(s_.retract_length, tool_));
        for (const Vec2& p : e.polyline) {
            Vec2 m = machine(p);
            if (has_pos_ && distance(m, pos_) < 1e-4) continue;
            out += "G1 X";
            append_number(out, m.x, 3);
            out += " Y";
            append_number(out, m.y, 3);
            feed_line(s_.travel_speed, true);
            if (has_pos_) {
                moves.push_back({{m.x - pos_.x, m.y - pos_.y, 0}, 0, s_.travel_speed, false});
                travel_mm += distance(m, pos_);
            }
            pos_ = m;
            has_pos_ = true;
        }
    }

    // `seg_e_per_mm`: per segment for a bead of varying width, else empty (`e_per_mm` throughout)
    void extrude(const ExtrusionPath& e, double speed, double e_per_mm,
                 const std::vector<double>& seg_e_per_mm) {
        if (e.role != role_) {
            role_ = e.role;
            out += ";TYPE:";
            out += role_name(e.role);
            out += '\n';
        }
        write_width(segment_width(e, 0));
        travel_to(e.polyline.front());
        unretract();
        if (std::abs(speed * 60 - feed_) > 1e-6) {
            out += "G1";
            feed_line(speed, true);
        }
        size_t n = e.polyline.size();
        size_t count = e.closed ? n : n - 1;
        for (size_t k = 1; k <= count; ++k) {
            Vec2 m = machine(e.polyline[k % n]);
            double len = distance(m, pos_);
            if (len < 1e-5) continue;
            double de = len * e_per_mm;
            if (!seg_e_per_mm.empty()) {
                de = len * seg_e_per_mm[k - 1];
                write_width(e.widths[k - 1]);
            }
            out += "G1 X";
            append_number(out, m.x, 3);
            out += " Y";
            append_number(out, m.y, 3);
            if (!no_e_) {
                e_ += de;
                out += " E";
                append_number(out, relative_e_ ? de : e_, 5);
            }
            out += '\n';
            filament_[size_t(tool_)] += de;
            moves.push_back({{m.x - pos_.x, m.y - pos_.y, 0}, de, speed, true});
            pos_ = m;
        }
    }

    void reset_feed() { feed_ = -1; }

    void write_width(double w) {
        if (std::abs(w - width_) <= 1e-6) return;
        width_ = w;
        out += ";WIDTH:" + comment_number(w, 3) + "\n";
    }

  private:
    // One custom line's move (PrusaSlicer's G28: G1 to 0 on the named axes); XY in machine
    // coordinates, E in the writer's E mode (not carried into the writer's own E).
    void custom_line(const Motion& c) {
        if (c.kind == Motion::Other) return;
        if (c.has[4]) feed_ = c.value[4];
        if (c.kind == Motion::SetPosition) {
            if (c.has[3]) custom_e_ = c.value[3];
            return;
        }
        bool g28_all = c.kind == Motion::Home && !c.has[0] && !c.has[1] && !c.has[2];
        Vec2 from = has_pos_ ? pos_ : home_;
        double to[3] = {from.x, from.y, machine_z_};
        for (int a = 0; a < 3; ++a)
            if (g28_all || c.has[a]) to[a] = c.kind == Motion::Home ? 0 : c.value[a];
        double de = 0;
        if (c.kind == Motion::Move && c.has[3]) {
            de = relative_e_ ? c.value[3] : c.value[3] - custom_e_;
            custom_e_ = relative_e_ ? custom_e_ : c.value[3];
        }
        Vec3 delta{to[0] - from.x, to[1] - from.y, to[2] - machine_z_};
        double speed = feed_ > 0 ? feed_ / 60 : s_.travel_speed;
        if (norm(delta) > 1e-9 || std::abs(de) > 1e-9)
            moves.push_back({delta, de, speed, de > 0 && norm(delta) > 1e-9});
        (has_pos_ ? pos_ : home_) = Vec2{to[0], to[1]};
        machine_z_ = to[2];
    }

    void feed_line(double mm_s, bool newline) {
        double f = mm_s * 60;
        out += " F";
        append_number(out, f, 3);
        feed_ = f;
        if (newline) out += '\n';
    }

    const PrintSettings& s_;
    std::vector<double> retracted_, filament_;
    int tool_ = -1;
    double e_ = 0, z_ = 0, machine_z_ = 0, feed_ = -1, width_ = -1;
    Role role_ = Role::Refill;
    bool has_pos_ = false, lifted_ = false, no_e_ = false, relative_e_ = false;
    Vec2 pos_;
    Vec2 home_;            // the head's place for the estimate before the first travel
    double custom_e_ = 0;  // E as custom G-code sees it (absolute E mode)
};

bool mentions(const std::string& text, const char* code) {
    size_t at = 0;
    std::string c = code;
    while ((at = text.find(c, at)) != std::string::npos) {
        bool start = at == 0 || text[at - 1] == '\n' || text[at - 1] == ' ';
        if (start) return true;
        ++at;
    }
    return false;
}

}  // namespace

std::string format_duration(double seconds) {
    long t = std::lround(std::max(0.0, seconds));
    long d = t / 86400, h = (t / 3600) % 24, m = (t / 60) % 60, s = t % 60;
    std::string out;
    if (d) out += std::to_string(d) + "d ";
    if (d || h) out += std::to_string(h) + "h ";
    if (d || h || m) out += std::to_string(m) + "m ";
    out += std::to_string(s) + "s";
    return out;
}

std::string expand_placeholders(const std::string& text, const PrintSettings& s,
                                const PlaceholderContext& c) {
    std::string out;
    const auto& table = setting_table();
    for (size_t k = 0; k < text.size(); ++k) {
        char open = text[k];
        if (open != '[' && open != '{') {
            out += open;
            continue;
        }
        char close = open == '[' ? ']' : '}';
        size_t end = text.find(close, k + 1);
        if (end == std::string::npos || end - k > 64) {
            out += open;
            continue;
        }
        std::string name = text.substr(k + 1, end - k - 1);
        int index = -1;
        if (open == '{') {
            size_t b = name.find('[');
            if (b != std::string::npos && name.back() == ']') {
                index = std::atoi(name.substr(b + 1).c_str());
                name = name.substr(0, b);
            }
        } else {
            size_t u = name.rfind('_');
            if (u != std::string::npos && u + 1 < name.size() &&
                name.find_first_not_of("0123456789", u + 1) == std::string::npos) {
                std::string base = name.substr(0, u);
                bool known = std::any_of(table.begin(), table.end(),
                                         [&](const SettingInfo& i) { return base == i.name; });
                if (known) {
                    index = std::atoi(name.substr(u + 1).c_str());
                    name = base;
                }
            }
        }
        std::string value;
        bool found = true;
        if (name == "current_extruder")
            value = std::to_string(c.current_extruder);
        else if (name == "next_extruder")
            value = std::to_string(c.next_extruder);
        else if (name == "previous_extruder")
            value = std::to_string(c.previous_extruder);
        else if (name == "layer_num")
            value = std::to_string(c.layer_num);
        else if (name == "layer_z")
            value = number(c.layer_z, 3);
        else if (name == "input_filename_base")
            value = c.input_filename_base;
        else {
            auto it = std::find_if(table.begin(), table.end(),
                                   [&](const SettingInfo& i) { return name == i.name; });
            if (it == table.end()) {
                found = false;
            } else {
                value = format_setting(s, *it);
                if (it->type == SettingType::Floats || it->type == SettingType::Points) {
                    int i = index >= 0 ? index : c.current_extruder;
                    std::vector<std::string> parts;
                    size_t a = 0;
                    while (true) {
                        size_t b = value.find(',', a);
                        parts.push_back(value.substr(a, b == std::string::npos ? b : b - a));
                        if (b == std::string::npos) break;
                        a = b + 1;
                    }
                    value = parts[std::min(parts.size() - 1, size_t(std::max(0, i)))];
                }
            }
        }
        if (!found) {
            out += open;
            continue;
        }
        out += value;
        k = end;
    }
    return out;
}

namespace {

// Which extruders print, the first of them, and whether the G-code names tools (T0, M104 T1).
struct ToolUse {
    int tools = 1, first = 0;
    std::vector<char> used;
    bool multi = false;
};

ToolUse tools_used(const std::vector<Layer>& layers) {
    ToolUse u;
    for (const Layer& l : layers)
        for (const ExtrusionPath& e : l.paths) u.tools = std::max(u.tools, e.extruder + 1);
    u.used.assign(size_t(u.tools), 0);
    int first = -1;
    for (const Layer& l : layers)
        for (const ExtrusionPath& e : l.paths) {
            u.used[size_t(e.extruder)] = 1;
            if (first < 0) first = e.extruder;
        }
    u.first = first < 0 ? 0 : first;
    u.multi = std::count(u.used.begin(), u.used.end(), 1) > 1 || u.tools > 1;
    return u;
}

// The state of one G-code file being written.
struct Job {
    Job(const PrintSettings& settings, const ToolUse& use, const GcodeOptions& o)
        : s(settings), t(use), w(settings, use.tools) {
        ctx.current_extruder = t.first;
        ctx.next_extruder = t.first;
        ctx.input_filename_base = o.source_name;
        bed = per_extruder(s.first_layer_bed_temperature, t.first);
        klipper = s.gcode_flavor == GcodeFlavor::Klipper;
        const std::string label = o.source_name.empty() ? "model" : o.source_name;
        for (char c : label) object_name += std::isalnum((unsigned char)c) ? c : '_';
    }
    void temp_cmd(const char* code, int tool, double value, const char* comment) {
        std::string line = code;
        if (t.multi) line += " T" + std::to_string(tool);
        line += " S" + number(value, 0) + " ; " + comment + "\n";
        w.out += line;
    }
    const PrintSettings& s;
    ToolUse t;
    Writer w;
    PlaceholderContext ctx;
    double bed = 0;  // first layer bed temperature
    bool fan_on = false, klipper = false;
    std::string object_name;  // the object label (M486 / EXCLUDE_OBJECT)
};

// The generator line and the extrusion widths, as PrusaSlicer's header gives them.
void write_header(Job& j, const GcodeOptions& o) {
    const PrintSettings& s = j.s;
    const double flh = first_layer_height(s);
    auto width_line = [&](const char* what, Role r, bool first) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "; %s extrusion width = %.2fmm\n", what,
                      extrusion_width(s, r, j.t.first, first, flh));
        j.w.out += buf;
    };
    j.w.out += "; generated by " + o.generator + " on " +
               (o.date_time.empty() ? now_text() : o.date_time) + "\n\n; \n\n";
    width_line("external perimeters", Role::ExternalPerimeter, false);
    width_line("perimeters", Role::Perimeter, false);
    width_line("infill", Role::InternalInfill, false);
    width_line("solid infill", Role::SolidInfill, false);
    width_line("top infill", Role::TopSolidInfill, false);
    if (s.support_material) width_line("support material", Role::SupportMaterial, false);
    width_line("first layer", Role::Perimeter, true);
    j.w.out += "\nM107\n";
}

// Temperatures around the start G-code (unless it sets them), units, E mode, the first tool and
// the object definition.
void write_start(Job& j) {
    const PrintSettings& s = j.s;
    Writer& w = j.w;
    bool start_sets_bed = mentions(s.start_gcode, "M190") || mentions(s.start_gcode, "M140");
    bool start_sets_temp = mentions(s.start_gcode, "M104") || mentions(s.start_gcode, "M109");
    if (j.bed > 0 && !start_sets_bed)
        w.out +=
            "M190 S" + number(j.bed, 0) + " ; set bed temperature and wait for it to be reached\n";
    if (!start_sets_temp)
        for (int t = 0; t < j.t.tools; ++t)
            if (j.t.used[size_t(t)])
                j.temp_cmd("M104", t, per_extruder(s.first_layer_temperature, t),
                           "set temperature");
    w.out += ";TYPE:Custom\n";
    w.custom(expand_placeholders(s.start_gcode, s, j.ctx));
    if (!start_sets_temp)
        for (int t = 0; t < j.t.tools; ++t)
            if (j.t.used[size_t(t)])
                j.temp_cmd("M109", t, per_extruder(s.first_layer_temperature, t),
                           "set temperature and wait for it to be reached");
    w.out += "G21 ; set units to millimeters\nG90 ; use absolute coordinates\n";
    w.out += s.use_relative_e_distances ? "M83 ; use relative distances for extrusion\n"
                                        : "M82 ; use absolute distances for extrusion\n";
    w.out += "G92 E0\n";
    if (j.t.multi) w.out += 'T', w.out += std::to_string(j.t.first), w.out += '\n';
    w.set_tool(j.t.first);
    // object labels, so that a host can cancel the object (one object: the whole model)
    if (s.gcode_label_objects) {
        if (j.klipper)
            w.out += "EXCLUDE_OBJECT_DEFINE NAME=" + j.object_name + "\n";
        else
            w.out += "M486 T1\n";
    }
}

// The layer change: its comments and custom G-code, the Z move, the temperatures of the second
// layer and the fan.
void write_layer_change(Job& j, const Layer& layer) {
    const PrintSettings& s = j.s;
    Writer& w = j.w;
    w.out += ";LAYER_CHANGE\n;Z:" + comment_number(layer.z, 3) +
             "\n;HEIGHT:" + comment_number(layer.height, 3) + "\n";
    j.ctx.layer_num = layer.index;
    j.ctx.layer_z = layer.z;
    if (!s.before_layer_gcode.empty())
        w.custom(expand_placeholders(s.before_layer_gcode, s, j.ctx));
    if (per_extruder(s.retract_layer_change, w.tool()) > 0)
        w.retract(per_extruder(s.retract_length, w.tool()));
    w.move_z(layer.z);
    if (!s.layer_gcode.empty()) w.custom(expand_placeholders(s.layer_gcode, s, j.ctx));
    if (layer.index == 1) {
        for (int t = 0; t < j.t.tools; ++t)
            if (j.t.used[size_t(t)] &&
                per_extruder(s.temperature, t) != per_extruder(s.first_layer_temperature, t))
                j.temp_cmd("M104", t, per_extruder(s.temperature, t), "set temperature");
        double b = per_extruder(s.bed_temperature, j.t.first);
        if (b != j.bed) w.out += "M140 S" + number(b, 0) + " ; set bed temperature\n";
    }
    if (s.cooling && !j.fan_on && (s.fan_always_on || layer.index >= s.disable_fan_first_layers) &&
        s.max_fan_speed > 0) {
        w.out += "M106 S" + number(255 * s.max_fan_speed / 100, 0) + "\n";
        j.fan_on = true;
    }
}

void write_tool_change(Job& j, int extruder) {
    const PrintSettings& s = j.s;
    Writer& w = j.w;
    j.ctx.previous_extruder = w.tool();
    j.ctx.next_extruder = extruder;
    w.retract(per_extruder(s.retract_length_toolchange, w.tool()));
    w.out += "; tool change\n";
    if (!s.toolchange_gcode.empty())
        w.custom(expand_placeholders(s.toolchange_gcode, s, j.ctx));
    else
        w.out += 'T', w.out += std::to_string(extruder), w.out += '\n';
    w.set_tool(extruder);
    w.reset_feed();
    j.ctx.current_extruder = extruder;
}

void write_layer(Job& j, const Layer& layer) {
    const PrintSettings& s = j.s;
    Writer& w = j.w;
    write_layer_change(j, layer);
    if (s.gcode_label_objects) {
        if (j.klipper)
            w.out += "EXCLUDE_OBJECT_START NAME=" + j.object_name + "\n";
        else
            w.out += "M486 S0\n";
    }
    for (const ExtrusionPath& e : layer.paths) {
        if (e.polyline.size() < 2) continue;
        if (e.extruder != w.tool()) write_tool_change(j, e.extruder);
        if (e.travel) {
            w.travel_along(e);
            continue;
        }
        Flow f;
        f.width = e.width;
        f.height = e.height;
        f.bridge =
            (e.role == Role::BridgeInfill || e.role == Role::OverhangPerimeter) && layer.index > 0;
        double e_per_mm = f.mm3_per_mm() * filament_per_mm3(s, e.extruder);
        std::vector<double> seg_e_per_mm;
        if (e.widths.size() == (e.closed ? e.polyline.size() : e.polyline.size() - 1)) {
            for (double width : e.widths) {
                f.width = width;
                seg_e_per_mm.push_back(f.mm3_per_mm() * filament_per_mm3(s, e.extruder));
            }
        }
        w.extrude(e, role_speed(s, e, layer.index == 0), e_per_mm, seg_e_per_mm);
    }
    if (s.gcode_label_objects) {
        if (j.klipper)
            w.out += "EXCLUDE_OBJECT_END NAME=" + j.object_name + "\n";
        else
            w.out += "M486 S-1\n";
    }
}

// The filament used, the time estimate and the settings, as PrusaSlicer's footer gives them.
void write_footer(Job& j, GcodeOutput& out) {
    const PrintSettings& s = j.s;
    Writer& w = j.w;
    out.filament_mm = w.filament();
    out.print_time_s = estimate_time(w.moves, machine_limits(s));
    out.travel_mm = w.travel_mm;
    std::string mm, cm3;
    double grams = 0;
    for (size_t t = 0; t < out.filament_mm.size(); ++t) {
        double d = per_extruder(s.filament_diameter, int(t));
        double v = out.filament_mm[t] * kPi / 4 * d * d / 1000;
        grams += v * per_extruder(s.filament_density, int(t));
        if (t) mm += ", ", cm3 += ", ";
        mm += number(out.filament_mm[t], 2);
        cm3 += number(v, 2);
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", grams);
    w.out += "; filament used [mm] = " + mm + "\n; filament used [cm3] = " + cm3 +
             "\n; total filament used [g] = " + buf +
             "\n; estimated printing time (normal mode) = " + format_duration(out.print_time_s) +
             "\n\n; prusaslicer_config = begin\n";
    std::vector<SettingInfo> sorted = setting_table();
    std::sort(sorted.begin(), sorted.end(), [](const SettingInfo& a, const SettingInfo& b) {
        return std::string(a.name) < b.name;
    });
    for (const SettingInfo& i : sorted)
        w.out += std::string("; ") + i.name + " = " + format_setting(s, i) + "\n";
    w.out += "; prusaslicer_config = end\n";
}

}  // namespace

GcodeOutput write_gcode(const std::vector<Layer>& layers, const PrintSettings& s,
                        const GcodeOptions& o) {
    Job j(s, tools_used(layers), o);
    write_header(j, o);
    write_start(j);
    for (const Layer& layer : layers) write_layer(j, layer);
    j.w.retract(per_extruder(s.retract_length, j.w.tool()));
    if (j.fan_on) j.w.out += "M107\n";
    j.w.out += ";TYPE:Custom\n";
    j.w.custom(expand_placeholders(s.end_gcode, s, j.ctx));
    GcodeOutput out;
    write_footer(j, out);
    out.text = std::move(j.w.out);
    return out;
}

}  // namespace fab::slicer
