// libFuzzer target: STL (binary and ASCII). Only InputError may escape parse_stl.
#include <string>

#include "core/error.h"
#include "fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::parse_stl(std::string(reinterpret_cast<const char*>(data), size), "fuzz.stl",
                       fuzz_limits());
    } catch (const fab::InputError&) {
    }
    return 0;
}
