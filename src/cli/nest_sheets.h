// `fabsynth nest` on drawings: parts from DXF/SVG files (or a JSON job listing them with
// copies and rotations) nested on sheets; one DXF and one SVG per sheet and a summary JSON.
#pragma once
#include <string>
#include <vector>

#include "furniture/nest.h"
#include "furniture/sheet_nest.h"

namespace fab::cli {

struct SheetOptions {
    std::vector<std::string> sheets;  // "WxH" or "WxH:COUNT", mm
    double kerf = 0;
    int copies = 1;
    std::string rotations = "0,90,180,270";
    furniture::SheetParams params;
};

// True when the inputs are drawings or a job rather than one strip-packing instance.
bool is_sheet_job(const std::vector<std::string>& inputs);

// `nest` carries --seconds, --seed, --chains and --spacing.
int run_sheet_nest(const std::vector<std::string>& inputs, const std::string& output,
                   const furniture::NestParams& nest, SheetOptions o);

}  // namespace fab::cli
