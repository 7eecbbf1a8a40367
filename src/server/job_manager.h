// The job queue behind the API: a job gets its own directory (in/ for uploads, out/ for results),
// waits in a FIFO queue, runs on one of a fixed pool of worker threads (each driving an isolated
// child process, see job_runner.h) and keeps its status, progress, preview and figures for the
// page to poll. Finished jobs beyond `keep_jobs` folders or `keep_bytes` on disk are removed with
// their directories, oldest first; folders a previous server left in the same workdir count too.
#pragma once
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "server/job_runner.h"
#include "server/pipeline.h"

namespace fab::server {

// A request the server refuses: HTTP status and one line for the client.
struct RequestError : std::runtime_error {
    RequestError(int status, const std::string& what) : std::runtime_error(what), status(status) {}
    int status;
};

struct Upload {
    std::string name;  // as the client sent it (sanitised before use)
    std::string content;
};

struct JobManagerOptions {
    std::filesystem::path workdir;       // jobs go to workdir/jobs/<id>/
    std::filesystem::path examples_dir;  // Pipeline::example_files are relative to it
    int workers = 2;
    JobLimits limits;
    size_t max_queued = 32;             // more waiting jobs → 503
    size_t keep_jobs = 50;              // job folders kept (finished ones are pruned)
    uintmax_t keep_bytes = 2ull << 30;  // bytes of job folders kept
    std::function<int(const std::vector<std::string>&)> run_command;
};

enum class JobStatus { Queued, Running, Done, Failed, Cancelled };
const char* to_string(JobStatus s);

class JobManager {
  public:
    JobManager(const Registry& registry, JobManagerOptions options);
    ~JobManager();  // cancels running jobs, joins the workers
    JobManager(const JobManager&) = delete;
    JobManager& operator=(const JobManager&) = delete;

    // Creates the job directory, writes params and uploads (names sanitised, unique), queues the
    // job and returns its id. `use_example` also copies the pipeline's example files.
    // Throws RequestError (400 bad upload, 404 unknown pipeline, 503 queue full).
    std::string submit(const std::string& pipeline, const Json& params,
                       const std::vector<Upload>& uploads, bool use_example);

    std::optional<Json> describe(const std::string& id) const;  // status JSON, nullopt if unknown
    Json list() const;
    bool cancel(const std::string& id);
    std::optional<std::filesystem::path> output_dir(const std::string& id) const;
    // Blocks until the job's state changes past `version` or timeout; returns the new version.
    long wait_change(const std::string& id, long version, std::chrono::milliseconds timeout) const;

  private:
    struct Job;
    void worker_loop();
    void run_job(const std::shared_ptr<Job>& job);
    Json describe_locked(const Job& job) const;
    void prune_locked();
    void adopt_leftovers();

    // A job folder of an earlier server on the same workdir: never listed, pruned first.
    struct Leftover {
        std::filesystem::path dir;
        uintmax_t bytes;
    };

    const Registry& registry_;
    JobManagerOptions options_;
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::condition_variable queue_cv_;
    std::map<std::string, std::shared_ptr<Job>> jobs_;
    std::deque<std::shared_ptr<Job>> queue_;
    std::vector<std::string> order_;  // ids by submission time
    std::deque<Leftover> leftovers_;  // oldest first
    bool stopping_ = false;
    std::vector<std::thread> workers_;
};

}  // namespace fab::server
