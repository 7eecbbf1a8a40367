// The Clean Color settings, one table (name, default, help), applied from `--set key=value`
// or `--key value` before the slicer's own settings see the arguments.
#pragma once
#include <string>
#include <vector>

#include "slicer/cleancolor/clean_color.h"

namespace fab::cleancolor {

struct CleanColorSetting {
    const char* name;
    const char* default_text;
    const char* help;
};
const std::vector<CleanColorSetting>& clean_color_settings();

// Applies a Clean Color key; false when the key is not one (seam_position only claims its
// Clean Color values hidden/occlusion). Bad values throw InputError.
bool apply_clean_color_setting(CleanColorParams& p, const std::string& key, const std::string& value);

}  // namespace fab::cleancolor
