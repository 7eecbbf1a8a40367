#include "cli/commands.h"
#include <cstdio>

namespace fab::cli {

int run_shelf_edit(const Args& args) {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("fabsynth shelf-edit: shelf editing is not built in this version yet.\n");
        return 0;
    }
    return not_built("shelf-edit", "shelf editing");
}

}  // namespace fab::cli
