// One way for every subcommand to read its options: CLI11, with --help and errors handled alike.
#pragma once
#include <string>

#include "cli/commands.h"

namespace CLI {
class App;
}

namespace fab::cli {

// Parses `args` (the arguments after the subcommand) into `app`. Returns false when --help was
// asked for: the help is printed and the command should return 0. A parse error (unknown option,
// missing value, failed check) throws one InputError that points at `fabsynth COMMAND --help`.
bool parse_args(CLI::App& app, const Args& args, const std::string& command);

}  // namespace fab::cli
