// libFuzzer target: Wavefront OBJ. Only InputError may escape parse_obj.
#include <string>

#include "core/error.h"
#include "fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::parse_obj(std::string(reinterpret_cast<const char*>(data), size), "fuzz.obj",
                       fuzz_limits());
    } catch (const fab::InputError&) {
    }
    return 0;
}
