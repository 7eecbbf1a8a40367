// A time limit shared by the steps of one run: each loop of MinWastage checks it between
// dockings and ends with the best state it holds (issue #19: every loop has an end).
#pragma once
#include "core/progress.h"

namespace fab::furniture {

struct Deadline {
    const Stopwatch* clock = nullptr;  // none: no limit
    double until = 1e300;              // seconds on `clock`
    bool passed() const { return clock && clock->seconds() >= until; }
};

}  // namespace fab::furniture
