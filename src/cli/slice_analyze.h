// The ooze side of `fabsynth slice`: the --analyze FILE.gcode ooze report for any slicer's
// G-code, and the Clean Color figures of the --report.
#pragma once
#include "cli/commands.h"
#include "core/json_io.h"
#include "slicer/cleancolor/figures.h"

namespace fab::cli {

// `fabsynth slice --analyze FILE.gcode [--set extruder_offset=0x0,33x0] [--report R.json]`.
int run_slice_analyze(const Args& args);

Json clean_color_report(const cleancolor::CleanColorFigures& f);
Json ooze_json(const cleancolor::OozeReport& r);

}  // namespace fab::cli
