#include "mechanism/drive.h"

#include "core/error.h"

namespace fab::mechanism {

namespace {

std::string name_of(const Scene& scene, int part) {
    return part == kBackground ? "the background" : scene.parts[part].name;
}

bool movable(const Scene& scene, const Joint& j) {
    auto moves = [&](int p) { return p != kBackground && !scene.parts[p].is_static; };
    return j.kind == JointKind::Hinge && (moves(j.a) || moves(j.b));
}

int named_joint(const Scene& scene, const std::string& spec, const std::string& file) {
    const int n = static_cast<int>(scene.joints.size());
    if (spec[0] == '#') {
        int k = 0;
        try {
            k = std::stoi(spec.substr(1));
        } catch (...) {
        }
        if (k < 1 || k > n || !movable(scene, scene.joints[k - 1]))
            throw InputError(file, "--drive " + spec + ": no such hinge (the scene has " +
                                       std::to_string(n) + " joints, numbered from #1)");
        return k - 1;
    }
    const size_t colon = spec.find(':');
    const int a = find_part(scene, spec.substr(0, colon));
    const int b =
        colon == std::string::npos ? kBackground : find_part(scene, spec.substr(colon + 1));
    if (a < 0 || (colon != std::string::npos && b < 0))
        throw InputError(file, "--drive " + spec + ": no part of that name");
    for (int k = 0; k < n; ++k) {
        const Joint& j = scene.joints[k];
        if (movable(scene, j) && ((j.a == a && j.b == b) || (j.a == b && j.b == a))) return k;
    }
    throw InputError(file, "--drive " + spec + ": no hinge joins " + name_of(scene, a) + " and " +
                               name_of(scene, b));
}

int default_joint(const Scene& scene) {
    for (int pass = 0; pass < 2; ++pass)
        for (size_t k = 0; k < scene.joints.size(); ++k) {
            const Joint& j = scene.joints[k];
            if (movable(scene, j) && (pass == 1 || j.b == kBackground)) return static_cast<int>(k);
        }
    return -1;
}

}  // namespace

std::string describe_joint(const Scene& scene, int k) {
    const Joint& j = scene.joints[k];
    return "hinge #" + std::to_string(k + 1) + " (" + name_of(scene, j.a) + " to " +
           name_of(scene, j.b) + ")";
}

std::string drive_scene(Scene& scene, const DriveParams& params, const std::string& file) {
    bool motor = false;
    for (const Joint& j : scene.joints) motor |= j.motor.on && !scene.parts[j.a].is_static;
    if (params.hinge.empty() && motor) return "";
    const int k =
        params.hinge.empty() ? default_joint(scene) : named_joint(scene, params.hinge, file);
    const std::string why = motor ? "" : "the scene has no motor; ";
    if (k < 0) return why + "no hinge to drive either: the mechanism is shown at rest";
    Motor& m = scene.joints[k].motor;
    m.on = true;
    m.sweep_deg = params.sweep_deg;
    m.period_s = params.period_s;
    m.max_torque = std::max(m.max_torque, 1e7);
    char detail[96];
    std::snprintf(detail, sizeof detail, " rocked by %g degrees each way every %g s",
                  params.sweep_deg, params.period_s);
    return why + describe_joint(scene, k) + detail +
           (params.hinge.empty() ? " (name another with --drive)" : "");
}

}  // namespace fab::mechanism
