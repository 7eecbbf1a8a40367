#include "server/pipeline.h"

#include "core/error.h"

namespace fab::server {

int JobContext::run(const std::vector<std::string>& args) const {
    if (!run_command) throw NotAvailable("this server cannot run fabsynth commands");
    return run_command(args);
}

const std::vector<std::string>& known_pipelines() {
    static const std::vector<std::string> names = {"slice", "mechanism", "furniture", "shelf",
                                                   "topopt"};
    return names;
}

}  // namespace fab::server
