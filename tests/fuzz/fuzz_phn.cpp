// libFuzzer target: the Algodoo .phn reader (a Thyme script parser) and the scene checks after it.
#include <string>

#include "core/error.h"
#include "mechanism/algodoo_import.h"
#include "mechanism/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::mechanism::Scene s = fab::mechanism::parse_phn(
            std::string(reinterpret_cast<const char*>(data), size), "fuzz.phn");
        fab::mechanism::validate_scene(s, "fuzz.phn");
    } catch (const fab::InputError&) {
    }
    return 0;
}
