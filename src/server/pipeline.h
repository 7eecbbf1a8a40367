// What a pipeline offers the server: one function from a job's inputs (parameters + uploaded
// files) to files in an output directory plus the run's figures. Each pipeline registers itself
// in src/server/jobs_<pipeline>.cpp (`void register_jobs_<pipeline>(Registry&)`; cmake/server.cmake
// finds those files and calls them), so adding a pipeline to the web app is one file.
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/json_io.h"

namespace fab::server {

// Everything a job function may use. It runs in a child process of the server (see
// job_runner.h): it may throw, crash or run out of memory without harming the server.
struct JobContext {
    Json params;                       // the request's "params" object
    std::filesystem::path input_dir;   // uploads (sanitised names) and example files
    std::vector<std::string> inputs;   // file names in input_dir, in upload order
    std::filesystem::path output_dir;  // every file written here is downloadable
    std::function<void(double fraction, const std::string& note)> progress;
    std::function<void(const Json& preview)> preview;  // live partial result for the page
    // Runs `fabsynth ARGS...` in this process (the CLI's own code path, so downloads match the
    // CLI byte for byte); empty when the host is not the fabsynth binary (unit tests).
    std::function<int(const std::vector<std::string>& args)> run_command;

    std::filesystem::path input(const std::string& name) const { return input_dir / name; }
    std::filesystem::path output(const std::string& name) const { return output_dir / name; }
    int run(const std::vector<std::string>& args) const;  // run_command or NotAvailable

    // Helpers for jobs_*.cpp: the first uploaded file ending in `ext` (empty if none); a JSON
    // value written into input_dir (returns its path); a JSON file of output_dir ({} if absent).
    std::string first_input(const std::string& ext) const;
    std::string write_input_json(const std::string& name, const Json& value) const;
    Json read_output_json(const std::string& name) const;
};

// Returns the run's figures (DESIGN.md "Report figures"), shown by the page and the API.
using PipelineFn = std::function<Json(JobContext&)>;

struct Pipeline {
    std::string name;   // URL segment: POST /api/<name>
    std::string title;  // tab title
    PipelineFn run;
    Json example_params = Json::object();    // what "Load example" fills in
    std::vector<std::string> example_files;  // relative to the examples dir, copied into in/
};

class Registry {
  public:
    void add(Pipeline p) { pipelines_[p.name] = std::move(p); }
    const Pipeline* find(const std::string& name) const {
        auto it = pipelines_.find(name);
        return it == pipelines_.end() ? nullptr : &it->second;
    }
    const std::map<std::string, Pipeline>& all() const { return pipelines_; }

  private:
    std::map<std::string, Pipeline> pipelines_;
};

// The pipelines compiled into this build (generated from the jobs_*.cpp files present).
void register_builtin_pipelines(Registry& registry);

// The five pipelines the web app has tabs for, whether or not they are in this build.
const std::vector<std::string>& known_pipelines();

}  // namespace fab::server
