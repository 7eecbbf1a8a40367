#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_slice(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth slice: the slicer is not built in this version yet.\n");
        return 0;
    }
    return not_built("slice", "the slicer");
}

}  // namespace fab::cli
