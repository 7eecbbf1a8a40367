// 3D affine transforms as row-major 3x4 matrices (the layout of Mesh::transform), for placing
// 3MF build items/components and AMF instances.
#pragma once
#include <array>
#include <cmath>
#include <utility>

#include "core/mesh.h"

namespace fab {

using Affine = std::array<double, 12>;

inline Affine affine_identity() {
    return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
}
inline Affine affine_scale(double s) {
    return {s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0};
}

// a after b: (a * b)(p) = a(b(p)).
inline Affine compose(const Affine& a, const Affine& b) {
    Affine r{};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 4; ++j) {
            double v = j == 3 ? a[4 * i + 3] : 0.0;
            for (int k = 0; k < 3; ++k) v += a[4 * i + k] * b[4 * k + j];
            r[4 * i + j] = v;
        }
    }
    return r;
}

inline double linear_determinant(const Affine& m) {
    return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
           m[2] * (m[4] * m[9] - m[5] * m[8]);
}

// Transforms a mesh; a mirroring transform also reverses the triangles so they keep facing out.
inline void apply_affine(Mesh& mesh, const Affine& m) {
    if (m == affine_identity()) return;
    mesh.transform(m);
    if (linear_determinant(m) < 0)
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace fab
