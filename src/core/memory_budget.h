// Sizes estimated before allocating: a grid, raster, set of instances or boards that would need
// more memory than the machine has is an input error (exit 2) said before any work, instead of
// minutes of swapping and "out of memory" (issue 19, rows 4, 6 and 8).
#pragma once
#include <string>

namespace fab {

// Bytes a run may use: FABSYNTH_MAX_MEMORY_MB when set, else 3/4 of the physical memory.
double memory_limit_bytes();

// Throws InputError(file, "WHAT needs about N GB of memory, over the M GB limit; HINT") when
// `bytes` (an estimate; NaN or infinite counts as over) exceeds memory_limit_bytes().
void check_memory(double bytes, const std::string& what, const std::string& file,
                  const std::string& hint = "");

}  // namespace fab
