// The argument loop shared by `fabsynth furniture` and `fabsynth nest`: CLI11 parses the
// subcommand's arguments; --help prints the real options; a parse error becomes an InputError
// naming the subcommand (exit code 2).
#pragma once
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "core/error.h"

namespace fab::cli {

// False when --help was printed (the command then returns 0).
inline bool parse_subcommand(CLI::App& app, const Args& args, const std::string& command) {
    std::vector<std::string> rev(args.rbegin(), args.rend());  // CLI11 takes them back to front
    try {
        app.parse(rev);
    } catch (const CLI::CallForHelp&) {
        std::printf("%s", app.help().c_str());
        return false;
    } catch (const CLI::ParseError& e) {
        throw InputError("", command + ": " + e.what());
    }
    return true;
}

}  // namespace fab::cli
