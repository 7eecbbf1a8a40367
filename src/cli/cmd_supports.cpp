#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_supports(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth supports: support-point detection is not built in this version yet.\n");
        return 0;
    }
    return not_built("supports", "support-point detection");
}

}  // namespace fab::cli
