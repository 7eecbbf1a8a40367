#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_furniture(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth furniture: the furniture optimiser is not built in this version yet.\n");
        return 0;
    }
    return not_built("furniture", "the furniture optimiser");
}

}  // namespace fab::cli
