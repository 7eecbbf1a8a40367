// libFuzzer target: AMF, plain XML or (input starting with "PK") zipped, then check_mesh.
#include <string>

#include "core/error.h"
#include "fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        std::string in(reinterpret_cast<const char*>(data), size);
        fab::Model model = fab::parse_amf(in, "fuzz.amf", fuzz_limits());
        for (const fab::Volume& v : model.volumes) fab::check_mesh(v.mesh);
    } catch (const fab::InputError&) {
    }
    return 0;
}
