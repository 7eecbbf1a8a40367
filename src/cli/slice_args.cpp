#include "cli/slice_args.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/mesh_io.h"

namespace fab::cli {

namespace {
constexpr int kMaxExtruders = 64;  // a tool-changer's worth; "T98" is a typo
}  // namespace

SliceArgs parse_slice_args(const Args& args, const char* command) {
    SliceArgs a;
    auto need = [&](size_t& k, const std::string& opt) -> std::string {
        if (k + 1 >= args.size())
            throw InputError("", std::string(command) + ": " + opt + " needs a value");
        return args[++k];
    };
    const auto& table = slicer::setting_table();
    for (size_t k = 0; k < args.size(); ++k) {
        std::string x = args[k];
        std::string inline_value;
        bool has_inline = false;
        if (x.rfind("--", 0) == 0 && x.find('=') != std::string::npos && x != "--set") {
            inline_value = x.substr(x.find('=') + 1);
            x = x.substr(0, x.find('='));
            has_inline = true;
        }
        auto value = [&](const std::string& opt) {
            return has_inline ? inline_value : need(k, opt);
        };
        if (x == "-h" || x == "--help")
            a.help = true;
        else if (x == "--clean-color" && !has_inline)
            a.settings.set("clean_color", "1", x);
        else if (x == "-o" || x == "--output")
            a.output = value(x);
        else if (x == "--config" || x == "--load") {
            a.configs.push_back(value(x));
            a.settings.load(a.configs.back());
        } else if (x == "--set") {
            std::string kv = need(k, x);
            size_t eq = kv.find('=');
            if (eq == std::string::npos)
                throw InputError("--set", "expected KEY=VALUE, got " + quote(kv));
            a.settings.set(kv.substr(0, eq), kv.substr(eq + 1), "--set");
        } else if (x == "--report")
            a.report = value(x);
        else if (x == "--preview")
            a.preview_dir = value(x);
        else if (x == "--preview-layers")
            a.preview_layers = value(x);
        else if (x == "--no-center" || x == "--dont-arrange")
            a.center = false;
        else if (x == "--date")
            a.date = value(x);
        else if (x == "--export-gcode" || x == "-g")
            continue;  // PrusaSlicer habit
        else if (x.rfind("--", 0) == 0) {
            std::string key = x.substr(2);
            for (char& c : key)
                if (c == '-') c = '_';
            bool known = false;
            for (const auto& i : table) known = known || key == i.name;
            if (!known)
                throw InputError(x, std::string("unknown option of ") + command +
                                        " (see fabsynth " + command + " --help)");
            a.settings.set(key, value(x), x);
        } else {
            int extruder = 0;
            size_t colon = x.rfind(':');
            if (colon != std::string::npos && colon + 1 < x.size() &&
                x.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
                extruder = std::stoi(x.substr(colon + 1));
                if (extruder < 1 || extruder > kMaxExtruders)
                    throw InputError(x, "extruder numbers start at 1 (PrusaSlicer's numbering)");
                x = x.substr(0, colon);
            }
            a.meshes.push_back({x, extruder});
        }
    }
    return a;
}

std::vector<std::string> slice_inputs(const SliceArgs& a) {
    std::vector<std::string> in = a.configs;
    for (const auto& m : a.meshes) in.push_back(m.first);
    return in;
}

Model load_slice_model(const SliceArgs& a, std::string& source_name) {
    Model all;
    for (const auto& [path, extruder] : a.meshes) {
        if (!std::filesystem::exists(path)) throw InputError(path, "no such file");
        Model m = read_model(path);
        if (m.volumes.empty()) throw InputError(path, "the file holds no mesh");
        for (Volume& v : m.volumes) {
            if (v.mesh.triangles.empty())
                throw InputError(path, "mesh '" + v.name + "' has no triangles");
            if (v.extruder > kMaxExtruders)
                throw InputError(path, "mesh '" + v.name + "' uses extruder " +
                                           std::to_string(v.extruder) + ", at most " +
                                           std::to_string(kMaxExtruders));
            if (extruder > 0) v.extruder = extruder;
            all.volumes.push_back(std::move(v));
        }
        if (source_name.empty()) source_name = std::filesystem::path(path).stem().string();
    }
    return all;
}

void check_print_settings(const slicer::PrintSettings& s) {
    double nozzle = 1e9;
    for (double d : s.nozzle_diameter) nozzle = std::min(nozzle, d);
    // PrusaSlicer refuses the same: a layer thicker than the nozzle is not squashed into a bead.
    if (s.layer_height > nozzle)
        throw InputError("layer_height", std::to_string(s.layer_height).substr(0, 8) +
                                             " mm is more than the nozzle diameter (" +
                                             std::to_string(nozzle).substr(0, 8) + " mm)");
    if (!s.first_layer_height.percent && s.first_layer_height.value > nozzle)
        throw InputError("first_layer_height",
                         std::to_string(s.first_layer_height.value).substr(0, 8) +
                             " mm is more than the nozzle diameter (" +
                             std::to_string(nozzle).substr(0, 8) + " mm)");
}

void print_settings_help() {
    std::printf(
        "\nsettings (PrusaSlicer 2.5 names and CLI defaults; --set KEY=VALUE or --key-name "
        "VALUE):\n");
    for (const auto& i : slicer::setting_table()) {
        std::string d = i.default_text;
        if (d.size() > 30) d = d.substr(0, 27) + "...";
        std::printf("  %-36s %-12s %s\n", i.name, d.c_str(), i.help);
    }
}

void warn_settings(const slicer::SettingsLoader& l) {
    if (!l.unknown_keys.empty()) {
        std::string list;
        for (size_t k = 0; k < l.unknown_keys.size() && k < 8; ++k)
            list += (k ? ", " : "") + l.unknown_keys[k];
        if (l.unknown_keys.size() > 8) list += ", ...";
        std::fprintf(stderr, "fabsynth: warning: %zu setting(s) not supported, ignored: %s\n",
                     l.unknown_keys.size(), list.c_str());
    }
    for (const std::string& w : l.warnings)
        std::fprintf(stderr, "fabsynth: warning: %s\n", w.c_str());
}

}  // namespace fab::cli
