// fabsynth-jobs: slicer
// The Slice tab: uploaded meshes (or the bundled two-colour example), one extruder each, an
// uploaded PrusaSlicer .ini as `--config`, settings as `--set KEY=VALUE`, through `fabsynth slice`;
// the page draws the layers from out.gcode.
#include <algorithm>

#include "core/error.h"
#include "core/json_io.h"
#include "server/pipeline.h"

namespace fab::server {

namespace {

bool has_suffix(const std::string& name, const std::string& ext) {
    std::string n = name;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
    return n.size() > ext.size() && n.compare(n.size() - ext.size(), ext.size(), ext) == 0;
}

bool is_mesh(const std::string& name) {
    for (const char* ext : {".stl", ".obj", ".3mf", ".amf"})
        if (has_suffix(name, ext)) return true;
    return false;
}

std::string setting_text(const Json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
    if (v.is_number()) return v.dump();
    throw InputError("params", "settings values must be strings, numbers or booleans");
}

Json run_slice_job(JobContext& ctx) {
    std::vector<std::string> meshes;
    for (const std::string& name : ctx.inputs)
        if (is_mesh(name)) meshes.push_back(ctx.input(name).string());
    if (meshes.empty())
        throw InputError("params", "upload at least one mesh (.stl, .obj, .3mf, .amf)");
    const Json extruders = ctx.params.value("extruders", Json::array());
    if (!extruders.is_array())
        throw InputError("params", "'extruders' must be an array of integers");
    std::string out = ctx.output_dir.string();
    std::vector<std::string> args = {"slice"};
    for (size_t k = 0; k < meshes.size(); ++k) {
        std::string arg = meshes[k];
        if (k < extruders.size()) {
            if (!extruders[k].is_number_integer() || extruders[k].get<int>() < 1 ||
                extruders[k].get<int>() > 16)
                throw InputError("params", "'extruders' entries must be integers in [1, 16]");
            arg += ':';  // appended in two steps: GCC 12 warns (-Wrestrict, a false positive) on
                         // ":" + string
            arg += std::to_string(extruders[k].get<int>());
        }
        args.push_back(arg);
    }
    args.insert(args.end(), {"-o", out + "/out.gcode", "--report", out + "/report.json"});
    for (const std::string& name : ctx.inputs)  // a PrusaSlicer profile; --set below overrides it
        if (has_suffix(name, ".ini"))
            args.insert(args.end(), {"--config", ctx.input(name).string()});
    const Json settings = ctx.params.value("settings", Json::object());
    if (!settings.is_object()) throw InputError("params", "'settings' must be an object");
    for (const auto& [key, value] : settings.items())
        args.insert(args.end(), {"--set", key + "=" + setting_text(value)});
    if (get_bool_or(ctx.params, "clean_color", false, "", "params"))
        args.push_back("--clean-color");
    if (ctx.params.contains("date"))
        args.insert(args.end(), {"--date", ctx.params["date"].get<std::string>()});
    ctx.run(args);
    return ctx.read_output_json("report.json");
}

}  // namespace

void register_jobs_slicer(Registry& r) {
    r.add({"slice",
           "Slice",
           run_slice_job,
           Json{{"settings", {{"layer_height", 0.2}, {"fill_density", "20%"}, {"perimeters", 2}}}},
           {"slice/dual_checker_a.stl", "slice/dual_checker_b.stl"}});
}

}  // namespace fab::server
