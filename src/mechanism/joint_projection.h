// Position-level correction of the joints of a simulated mechanism: the bodies move the least
// (mass weighted) so that the two ends of every hinge coincide and welded bodies keep their
// relative angle, by Newton steps on all the joints at once. Box2D's position iterations
// (Gauss–Seidel, one joint at a time, in float) leave a long scissor chain 0.24 mm apart at the
// hinges even at 32 substeps; the kinematics of a linkage is exact up to this projection's
// tolerance.
#pragma once
#include <vector>

#include "core/polygon.h"

namespace fab::mechanism {

struct ProjectedBody {
    Vec2 centre;  // world centre of mass
    double angle = 0;
    double inv_mass = 0, inv_inertia = 0;  // 0 and 0: does not move (static, the background)
    Vec2 velocity;                         // of the centre
    double spin = 0;
};

struct ProjectedJoint {
    int a = 0, b = 0;  // bodies
    Vec2 ra, rb;       // anchor on each, from its centre of mass in its own frame
    // A weld keeps angle(b) − angle(a) at reference_angle; so does a motor's hinge (driven), at
    // the angle the motor reached: the least correction of a long chain would otherwise turn the
    // two light parts at the motor back rather than the rest on, and undo the drive.
    bool weld = false;
    bool driven = false;  // with weld: the relative spin is kept too, not zeroed
    double reference_angle = 0;
};

// The worst distance between the two ends of a hinge (or of a weld's anchors).
double joint_error(const std::vector<ProjectedBody>& bodies,
                   const std::vector<ProjectedJoint>& joints);

// Moves the bodies until joint_error ≤ tolerance and every weld's angle is within 1e-9 rad, or
// max_iterations Newton steps were made, then takes out of their velocities what would pull the
// joints apart again (the same least correction, on J v = 0); returns the steps made.
int project_joints(std::vector<ProjectedBody>& bodies, const std::vector<ProjectedJoint>& joints,
                   double tolerance, int max_iterations = 8);

}  // namespace fab::mechanism
