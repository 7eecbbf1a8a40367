// Numbers where they enter (files, options): finite and inside a range that makes sense for what
// they are, so that 1e308, -0 or NaN never reach a solver (issue 19, row 18). One helper for
// every reader and option, so the message reads alike: "FILE: WHAT: 1e+308 is outside [a, b]".
#pragma once
#include <string>

namespace fab {

struct Range {
    double lo, hi;
    bool open_lo = false;  // lo itself excluded (a thickness must be > 0)
};

// v when finite and in r, else InputError(file, "WHAT: V is not finite / is outside [lo, hi]").
double checked(double v, Range r, const std::string& what, const std::string& file = "");
long long checked_int(long long v, long long lo, long long hi, const std::string& what,
                      const std::string& file = "");

// A whole option string as a number ("12", "1e3"; not "12abc", "", "nan"), then checked().
double parse_checked(const std::string& text, Range r, const std::string& what,
                     const std::string& file = "");

}  // namespace fab
