#include "core/checked.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace fab {

namespace {

std::string shown(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

}  // namespace

double checked(double v, Range r, const std::string& what, const std::string& file) {
    if (!std::isfinite(v))
        throw InputError(file, what + ": " + shown(v) + " is not a finite number");
    const bool below = r.open_lo ? !(v > r.lo) : v < r.lo;
    if (below || v > r.hi)
        throw InputError(file, what + ": " + shown(v) + " is outside " + (r.open_lo ? "(" : "[") +
                                   shown(r.lo) + ", " + shown(r.hi) + "]");
    return v;
}

long long checked_int(long long v, long long lo, long long hi, const std::string& what,
                      const std::string& file) {
    if (v < lo || v > hi)
        throw InputError(file, what + ": " + std::to_string(v) + " is outside " +
                                   std::to_string(lo) + ".." + std::to_string(hi));
    return v;
}

double parse_checked(const std::string& text, Range r, const std::string& what,
                     const std::string& file) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw InputError(file, what + ": expected a number, got " + quote(text));
    return checked(v, r, what, file);
}

}  // namespace fab
