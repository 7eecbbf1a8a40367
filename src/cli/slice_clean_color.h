// The Clean Color side of `fabsynth slice`: --clean-color and the per-stage settings, the
// --analyze FILE.gcode ooze report for any slicer's G-code, and the extra report figures.
#pragma once
#include "cli/commands.h"
#include "core/json_io.h"
#include "slicer/cleancolor/clean_color.h"

namespace fab::cli {

// Removes the Clean Color options from args (--clean-color, --set KEY=V and --key V of the
// Clean Color table) and applies them to p.
void take_clean_color_args(Args& args, cleancolor::CleanColorParams& p);

// `fabsynth slice --analyze FILE.gcode [--set extruder_offset=0x0,33x0] [--report R.json]`.
int run_slice_analyze(const Args& args);

Json clean_color_report(const cleancolor::CleanColorFigures& f);
Json ooze_json(const cleancolor::OozeReport& r);
void print_clean_color_help();

}  // namespace fab::cli
