#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_nest(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth nest: the nesting engine is not built in this version yet.\n");
        return 0;
    }
    return not_built("nest", "the nesting engine");
}

}  // namespace fab::cli
