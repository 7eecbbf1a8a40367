// Shared option parsing of `fabsynth slice` and `fabsynth supports`: meshes with optional
// ":EXTRUDER", settings from --config/--load files, --set KEY=VALUE and PrusaSlicer-style
// --layer-height 0.2 options (any key of the settings table).
#pragma once
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/mesh.h"
#include "slicer/settings.h"

namespace fab::cli {

struct SliceArgs {
    std::vector<std::pair<std::string, int>> meshes;  // path, extruder (0 = from the file)
    std::string output, report, preview_dir, preview_layers, date;
    std::vector<std::string> configs;  // --config/--load files (inputs: never an output)
    bool center = true;
    bool help = false;
    slicer::SettingsLoader settings;
};

SliceArgs parse_slice_args(const Args& args, const char* command);
// Reads and merges the meshes (extruder suffixes applied); errors name the file.
Model load_slice_model(const SliceArgs& a, std::string& source_name);
// Every file the command reads: the meshes and the --config files.
std::vector<std::string> slice_inputs(const SliceArgs& a);
// Settings that are valid alone but not together (a 10 mm layer on a 0.05 mm nozzle).
void check_print_settings(const slicer::PrintSettings& s);
void print_settings_help();
void warn_settings(const slicer::SettingsLoader& l);

}  // namespace fab::cli
