// Stiffness matrix of the bilinear square Q4 element in plane stress (top88, Andreassen et al.
// 2011, eq. for KE): unit Young's modulus, unit thickness; square elements make it independent
// of the element size. Local dof order: (x, y) of the lower-left, lower-right, upper-right and
// upper-left corners (counter-clockwise, y up).
#pragma once
#include <array>

namespace fab::topopt {

using ElementMatrix = std::array<double, 64>;  // row-major 8x8

ElementMatrix q4_stiffness(double nu);

// The same matrix by 2x2 Gauss quadrature of B^T D B (a cross-check for tests).
ElementMatrix q4_stiffness_by_quadrature(double nu);

}  // namespace fab::topopt
