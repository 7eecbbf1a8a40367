// Thesis 2.1.4.2: "The target area A is set to 10% and then reduced until the structure is
// disconnected. We select the last value generating a fully connected structure."
#include "core/error.h"
#include "topopt/topopt.h"

namespace fab::topopt {

VolumeSearch smallest_connected_volume(const Problem& p, const std::vector<double>& schedule,
                                       const std::vector<std::vector<Vec2>>& anchor_groups,
                                       const Options& options, const OutlineParams& params) {
    if (schedule.empty()) throw InputError("", "the volume schedule is empty");
    for (size_t k = 1; k < schedule.size(); ++k)
        if (!(schedule[k] < schedule[k - 1]))
            throw InputError("", "the volume schedule must decrease");
    Problem staged = p;
    staged.volfrac_schedule = schedule;
    // Every stage is run (warm starts chain them), then the stages are checked in order.
    Result all = optimize(staged, options, {});
    VolumeSearch out;
    for (size_t s = 0; s < all.stages.size(); ++s) {
        const Stage& st = all.stages[s];
        bool ok = check_group_connectivity(p, st.densities, anchor_groups, params).connected;
        if (!ok && s > 0) break;
        out.volfrac = ok ? st.volfrac : 0.0;
        out.connected = ok;
        out.result.densities = st.densities;
        out.result.compliance = st.compliance;
        double mean = 0;
        for (double v : st.densities) mean += v;
        out.result.volume_fraction = mean / double(st.densities.size());
        out.result.iterations += st.iterations;
        if (!ok) break;
    }
    out.result.stages = all.stages;
    out.result.compliance_history = all.compliance_history;
    out.result.change_history = all.change_history;
    out.result.setup_seconds = all.setup_seconds;
    out.result.seconds = all.seconds;
    out.result.converged = all.converged;
    return out;
}

}  // namespace fab::topopt
