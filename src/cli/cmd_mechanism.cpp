#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_mechanism(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth mechanism: the mechanism pipeline is not built in this version yet.\n");
        return 0;
    }
    return not_built("mechanism", "the mechanism pipeline");
}

}  // namespace fab::cli
