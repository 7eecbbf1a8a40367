// libFuzzer target: our mechanism scene JSON (parts, joints, motors) and its validation.
#include <string>

#include "core/error.h"
#include "mechanism/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::mechanism::Scene s = fab::mechanism::parse_scene_json(
            std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
        fab::mechanism::validate_scene(s, "fuzz.json");
    } catch (const fab::InputError&) {
    }
    return 0;
}
