// The subcommands of `fabsynth`. Each lives in its own cmd_<name>.cpp: it parses its options,
// calls the library and writes outputs; it returns the exit code. InputError escaping a command
// becomes "fabsynth: error: ..." with exit code 2 (see main.cpp).
#pragma once
#include <string>
#include <vector>

#include "core/error.h"

namespace fab::cli {

using Args = std::vector<std::string>;  // arguments after the subcommand name

int run_slice(const Args& args);
int run_supports(const Args& args);
int run_topopt(const Args& args);
int run_mechanism(const Args& args);
int run_furniture(const Args& args);
int run_nest(const Args& args);
int run_shelf(const Args& args);
int run_shelf_edit(const Args& args);
int run_serve(const Args& args);
int run_info(const Args& args);

// Shared option handling: strips --quiet/--progress/--threads N (applied globally) from args.
Args apply_common_options(const Args& args);

// Runs f(); an InputError it throws without a file (a library stage cannot know it: "the
// stiffness matrix is singular") is rethrown naming `file`, the command's input.
template <class F>
auto naming_input(const std::string& file, F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const InputError& e) {
        if (!e.file().empty()) throw;
        throw InputError(file, e.what());
    }
}

// For commands whose pipeline is not in this build: message and exit code 1.
int not_built(const std::string& command, const std::string& issue_title);

}  // namespace fab::cli
