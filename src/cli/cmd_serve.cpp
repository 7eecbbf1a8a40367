#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_serve(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth serve: the web app is not built in this version yet.\n");
        return 0;
    }
    return not_built("serve", "the web app");
}

}  // namespace fab::cli
