// Reading a topology-optimisation problem from JSON (millimetres). Format (docs/readme/topopt.md):
//   { "domain": {"width": 120, "height": 40, "origin": [0, 0]}, "element_size": 1,
//     "material": {"E": 2300, "nu": 0.35, "Emin_ratio": 1e-9, "thickness": 1},
//     "volfrac": 0.3 | "volfrac_schedule": [0.3, 0.25], "penal": 3, "rmin": 1.5 (elements),
//     "filter": "sensitivity" | "density" | "none", "max_iter": 200, "tol": 0.01,
//     "supports": [{"point": [0, 0], "fix": "xy"}, {"segment": [[0, 0], [0, 40]], "fix": "x"}],
//     "loads": [{"case": 0, "point": [120, 0], "force": [0, -1]}],
//     "passive": [{"type": "void", "circle": {"center": [60, 20], "radius": 8}},
//                 {"type": "solid", "rect": [[0, 0], [10, 40]]}] }
// Every place (point, segment, rect, circle, polygon) is in mm; a force on several nodes is the
// total, split evenly. Errors name the file and the field.
#pragma once
#include <string>

#include "core/json_io.h"
#include "topopt/topopt.h"

namespace fab::topopt {

// `anchors`, when given, receives one group of mm points per support and per load (their nodes),
// for check_group_connectivity.
Problem problem_from_json(const Json& j, const std::string& file,
                          std::vector<std::vector<Vec2>>* anchors = nullptr);
Problem read_problem(const std::string& path, std::vector<std::vector<Vec2>>* anchors = nullptr);

Filter parse_filter(const std::string& name, const std::string& file);  // throws InputError
std::string filter_name(Filter f);

}  // namespace fab::topopt
