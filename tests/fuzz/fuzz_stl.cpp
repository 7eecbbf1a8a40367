// libFuzzer target: STL (binary and ASCII). Only InputError may escape parse_stl; check_mesh runs
// on what it returns.
#include <string>

#include "core/error.h"
#include "fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        std::string in(reinterpret_cast<const char*>(data), size);
        fab::check_mesh(fab::parse_stl(in, "fuzz.stl", fuzz_limits()));
    } catch (const fab::InputError&) {
    }
    return 0;
}
