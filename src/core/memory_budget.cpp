#include "core/memory_budget.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace fab {

double memory_limit_bytes() {
    if (const char* mb = std::getenv("FABSYNTH_MAX_MEMORY_MB")) {
        const double v = std::atof(mb);
        if (v > 0) return v * 1024 * 1024;
    }
    const double pages = double(::sysconf(_SC_PHYS_PAGES)), page = double(::sysconf(_SC_PAGE_SIZE));
    return pages > 0 && page > 0 ? 0.75 * pages * page : 4e9;
}

void check_memory(double bytes, const std::string& what, const std::string& file,
                  const std::string& hint) {
    const double limit = memory_limit_bytes();
    if (std::isfinite(bytes) && bytes <= limit) return;
    char b[160];
    if (std::isfinite(bytes) && bytes < 1e18)
        std::snprintf(b, sizeof b, " needs about %.3g GB of memory, over the %.3g GB limit",
                      bytes / 1e9, limit / 1e9);
    else
        std::snprintf(b, sizeof b, " needs more memory than any machine has (limit %.3g GB)",
                      limit / 1e9);
    throw InputError(file, what + b + (hint.empty() ? "" : "; " + hint));
}

}  // namespace fab
