// Simulating the 2D mechanism (thesis 2.1.2.1) with Box2D 2.4: fixed 60 Hz frames until a prior
// configuration recurs (periodic motion) or max_time; part poses and background-joint reactions.
#pragma once
#include <set>
#include <utility>
#include <vector>

#include "mechanism/scene.h"

namespace fab::mechanism {

struct SimulationParams {
    double frequency = 60.0;          // Hz, frames recorded (Algodoo's rate)
    int substeps = 4;                 // Box2D steps per frame (stiffer joints), at first
    double max_hinge_drift_mm = 0.1;  // else the substeps double (a quarter of the pin clearance)
    int max_substeps = 32;
    int velocity_iterations =
        30;  // 10 let overconstrained loops (scissors) drift 2 mm at the hinges
    int position_iterations = 30;
    // After each step, bodies are projected onto their joints (joint_projection.h) when a joint is
    // more than this apart (< 0: never), to within the tolerance.
    double projection_trigger_mm = 0.01;
    double projection_tolerance_mm = 1e-4;
    double max_time = -1;           // s; < 0: the scene's
    double min_recurrence_s = 0.5;  // a configuration must be this old to count as a recurrence
    double recurrence_mm = 0.5;     // position tolerance of a recurrence
    double recurrence_deg = 1.0;    // angle tolerance of a recurrence
};

struct Frame {
    double time = 0;
    std::vector<Pose> poses;  // per part (hidden ones too)
    std::vector<Vec2>
        reactions;  // per joint: force on the background (N at scene scale), 0 if none
};

struct Simulation {
    std::vector<Frame> frames;               // T frames, t ∈ [0, T)
    bool periodic = false;                   // stopped because a configuration recurred
    int recurred_frame = -1;                 // the earlier frame that the last one matches
    int substeps = 0;                        // Box2D steps per frame that were used
    double hinge_drift_mm = 0;               // worst distance between the two ends of a hinge
    std::set<std::pair<int, int>> contacts;  // part pairs (i < j) in contact at some frame
    std::set<std::pair<int, int>>
        colliding;  // part pairs (i < j) whose collision filters allow contact
};

Simulation simulate(const Scene& scene, const SimulationParams& params = {});

}  // namespace fab::mechanism
