#include "cli/parse_args.h"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "core/error.h"

namespace fab::cli {

bool parse_args(CLI::App& app, const Args& args, const std::string& command) {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        std::printf("%s", app.help().c_str());
        return false;
    } catch (const CLI::ParseError& e) {
        throw InputError("", command + ": " + e.what() + " (see fabsynth " + command + " --help)");
    }
    return true;
}

}  // namespace fab::cli
