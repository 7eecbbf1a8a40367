#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_topopt(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth topopt: topology optimisation is not built in this version yet.\n");
        return 0;
    }
    return not_built("topopt", "topology optimisation");
}

}  // namespace fab::cli
