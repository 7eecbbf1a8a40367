// Scenes drawn without a motor (a scissor lift, a see-saw): nothing would move, so one hinge is
// rocked back and forth to sample the range of motion the maker expects. The user names it
// (`--drive`), or the first hinge to the background (else the first hinge between two parts)
// is taken, and the choice is reported.
#pragma once
#include <string>

#include "mechanism/scene.h"

namespace fab::mechanism {

struct DriveParams {
    std::string hinge;        // "" (automatic, only without motors), "#N" (N-th joint, from 1),
                              // "PART" (its hinge to the background) or "PART:PART"
    double sweep_deg = 30.0;  // amplitude of the rocking
    double period_s = 4.0;
};

// Returns what was done, for the report ("" when the scene's own motors drive it). Throws
// InputError(file, ...) when the named hinge does not exist.
std::string drive_scene(Scene& scene, const DriveParams& params, const std::string& file = "");

// "hinge #3 (arm to the background)"
std::string describe_joint(const Scene& scene, int joint);

}  // namespace fab::mechanism
