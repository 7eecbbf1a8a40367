#include "server/pipeline.h"

#include "core/error.h"

namespace fab::server {

int JobContext::run(const std::vector<std::string>& args) const {
    if (!run_command) throw NotAvailable("this server cannot run fabsynth commands");
    return run_command(args);
}

std::string JobContext::first_input(const std::string& ext) const {
    for (const std::string& name : inputs)
        if (name.size() >= ext.size() &&
            name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
            return input(name).string();
    return "";
}

std::string JobContext::write_input_json(const std::string& name, const Json& value) const {
    std::string path = input(name).string();
    write_json_file(path, value);
    return path;
}

Json JobContext::read_output_json(const std::string& name) const {
    std::error_code ec;
    if (!std::filesystem::exists(output(name), ec)) return Json::object();
    return read_json_file(output(name).string());
}

const std::vector<std::string>& known_pipelines() {
    static const std::vector<std::string> names = {"slice", "mechanism", "furniture", "shelf",
                                                   "topopt"};
    return names;
}

}  // namespace fab::server
