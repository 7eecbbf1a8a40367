// libFuzzer target: AMF, plain XML or (input starting with "PK") zipped.
#include <string>

#include "core/error.h"
#include "fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::parse_amf(std::string(reinterpret_cast<const char*>(data), size), "fuzz.amf",
                       fuzz_limits());
    } catch (const fab::InputError&) {
    }
    return 0;
}
