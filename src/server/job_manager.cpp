#include "server/job_manager.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <regex>

#include "core/atomic_file.h"
#include "server/security.h"

namespace fab::server {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* to_string(JobStatus s) {
    switch (s) {
        case JobStatus::Queued:
            return "queued";
        case JobStatus::Running:
            return "running";
        case JobStatus::Done:
            return "done";
        case JobStatus::Failed:
            return "failed";
        case JobStatus::Cancelled:
            return "cancelled";
    }
    return "?";
}

struct JobManager::Job {
    std::string id, pipeline;
    fs::path dir;
    std::vector<std::string> inputs;
    Json params;
    JobStatus status = JobStatus::Queued;
    double progress = 0;
    std::string note, error, error_kind, log;
    Json preview, figures = Json::object();
    Clock::time_point created = Clock::now(), started, finished;
    long version = 0, preview_version = 0;
    uintmax_t bytes = 0;  // on disk: the inputs, then the whole folder once finished
    bool cancel = false;
    bool finished_state() const {
        return status != JobStatus::Queued && status != JobStatus::Running;
    }
};

// Bytes of the regular files under dir, symlinks not followed.
static uintmax_t folder_bytes(const fs::path& dir) {
    uintmax_t total = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        std::error_code e2;
        if (it->symlink_status(e2).type() != fs::file_type::regular) continue;
        uintmax_t size = it->file_size(e2);
        if (!e2) total += size;
    }
    return total;
}

JobManager::JobManager(const Registry& registry, JobManagerOptions options)
    : registry_(registry), options_(std::move(options)) {
    fs::create_directories(options_.workdir / "jobs");
    adopt_leftovers();
    int n = std::max(1, options_.workers);
    for (int i = 0; i < n; ++i) workers_.emplace_back([this] { worker_loop(); });
}

JobManager::~JobManager() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        for (auto& [id, job] : jobs_) job->cancel = true;
    }
    queue_cv_.notify_all();
    for (auto& t : workers_) t.join();
}

static bool valid_id(const std::string& id) {
    static const std::regex re("[0-9a-f]{16}");
    return std::regex_match(id, re);
}

// Job folders of an earlier run are not served again (their state is gone), but they count
// against the limits and are the first to go, so a restarted server does not grow without bound.
void JobManager::adopt_leftovers() {
    std::vector<std::pair<fs::file_time_type, fs::path>> found;
    std::error_code ec;
    for (auto it = fs::directory_iterator(options_.workdir / "jobs", ec);
         !ec && it != fs::directory_iterator(); it.increment(ec)) {
        std::error_code e2;
        if (it->symlink_status(e2).type() != fs::file_type::directory ||
            !valid_id(it->path().filename().string()))
            continue;
        found.emplace_back(fs::last_write_time(it->path(), e2), it->path());
    }
    std::sort(found.begin(), found.end());
    for (const auto& [time, dir] : found) leftovers_.push_back({dir, folder_bytes(dir)});
    std::lock_guard<std::mutex> lock(mutex_);
    prune_locked();
}

std::string JobManager::submit(const std::string& pipeline, const Json& params,
                               const std::vector<Upload>& uploads, bool use_example) {
    const Pipeline* p = registry_.find(pipeline);
    if (!p) throw RequestError(404, "pipeline '" + pipeline + "' is not in this build");
    if (!params.is_object()) throw RequestError(400, "'params' must be a JSON object");
    {
        std::lock_guard<std::mutex> lock(mutex_);
        size_t waiting = std::count_if(jobs_.begin(), jobs_.end(), [](auto& kv) {
            return kv.second->status == JobStatus::Queued;
        });
        if (waiting >= options_.max_queued)
            throw RequestError(
                503, "too many jobs waiting (" + std::to_string(waiting) + "); try later");
    }
    auto job = std::make_shared<Job>();
    job->id = random_hex(8);
    job->pipeline = pipeline;
    job->params = params;
    job->dir = options_.workdir / "jobs" / job->id;
    fs::create_directories(job->dir / "in");
    fs::create_directories(job->dir / "out");
    auto add_input = [&](const std::string& client_name, const std::string& bytes) {
        auto safe = sanitize_upload_name(client_name);
        if (!safe) throw RequestError(400, "bad upload file name '" + client_name + "'");
        std::string name = *safe;
        for (int k = 1;
             std::find(job->inputs.begin(), job->inputs.end(), name) != job->inputs.end(); ++k) {
            size_t dot = safe->rfind('.');
            name = dot == std::string::npos
                       ? *safe + "-" + std::to_string(k)
                       : safe->substr(0, dot) + "-" + std::to_string(k) + safe->substr(dot);
        }
        auto path = resolve_inside(job->dir / "in", name);
        if (!path) throw RequestError(400, "bad upload file name '" + client_name + "'");
        write_file_atomic(path->string(), bytes);
        job->inputs.push_back(name);
    };
    try {
        if (use_example)
            for (const std::string& rel : p->example_files)
                add_input(fs::path(rel).filename().string(),
                          read_file((options_.examples_dir / rel).string()));
        for (const Upload& u : uploads) add_input(u.name, u.content);
        // Compact: indented output grows with the square of the nesting depth.
        write_file_atomic((job->dir / "params.json").string(), params.dump() + "\n");
        job->bytes = folder_bytes(job->dir);
    } catch (...) {
        std::error_code ec;
        fs::remove_all(job->dir, ec);
        throw;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        jobs_[job->id] = job;
        order_.push_back(job->id);
        queue_.push_back(job);
        prune_locked();
    }
    queue_cv_.notify_one();
    return job->id;
}

// Removes the oldest folders until both limits hold: leftovers first, then finished jobs, never
// a queued or running job nor the newest one (its result has just been shown).
void JobManager::prune_locked() {
    auto over = [&] {
        uintmax_t bytes = 0;
        for (const Leftover& l : leftovers_) bytes += l.bytes;
        for (const std::string& id : order_) bytes += jobs_[id]->bytes;
        return leftovers_.size() + order_.size() > options_.keep_jobs ||
               bytes > options_.keep_bytes;
    };
    std::error_code ec;
    while (over()) {
        if (!leftovers_.empty()) {
            fs::remove_all(leftovers_.front().dir, ec);
            leftovers_.pop_front();
            continue;
        }
        auto last = order_.empty() ? order_.end() : std::prev(order_.end());
        auto it = std::find_if(order_.begin(), last,
                               [&](const std::string& id) { return jobs_[id]->finished_state(); });
        if (it == last) return;
        fs::remove_all(jobs_[*it]->dir, ec);
        jobs_.erase(*it);
        order_.erase(it);
    }
}

void JobManager::worker_loop() {
    for (;;) {
        std::shared_ptr<Job> job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
            if (stopping_) return;
            job = queue_.front();
            queue_.pop_front();
            if (job->cancel) continue;
            job->status = JobStatus::Running;
            job->started = Clock::now();
            ++job->version;
        }
        changed_.notify_all();
        try {
            run_job(job);
        } catch (const std::exception& e) {  // never lose a worker thread
            std::lock_guard<std::mutex> lock(mutex_);
            job->status = JobStatus::Failed;
            job->error = std::string("internal error: ") + e.what();
            job->error_kind = "internal";
            job->finished = Clock::now();
            ++job->version;
        }
        changed_.notify_all();
    }
}

void JobManager::run_job(const std::shared_ptr<Job>& job) {
    const Pipeline* p = registry_.find(job->pipeline);
    JobContext ctx;
    ctx.params = job->params;
    ctx.input_dir = job->dir / "in";
    ctx.inputs = job->inputs;
    ctx.output_dir = job->dir / "out";
    ctx.run_command = options_.run_command;
    RunEvents events;
    auto update = [&](auto&& f) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            f(*job);
            ++job->version;
        }
        changed_.notify_all();
    };
    events.on_progress = [&](double f, const std::string& note) {
        update([&](Job& j) {
            j.progress = std::clamp(f, 0.0, 1.0);
            j.note = note;
        });
    };
    events.on_preview = [&](const Json& preview) {
        update([&](Job& j) {
            j.preview = preview;
            ++j.preview_version;
        });
    };
    events.cancelled = [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        return job->cancel;
    };
    RunOutcome out;
    try {
        out = run_isolated(p->run, ctx, options_.limits, events);
    } catch (const std::exception& e) {
        out.ok = false;
        out.error_kind = "internal";
        out.error = std::string("could not start the job: ") + e.what();
    }
    try {
        fab::write_file_atomic((job->dir / "log.txt").string(), out.log);
    } catch (const std::exception&) {
        // the log stays available through the API; a full disk must not stop the worker
    }
    uintmax_t bytes = folder_bytes(job->dir);
    update([&](Job& j) {
        j.finished = Clock::now();
        j.bytes = bytes;
        j.log = out.log;
        if (out.ok) {
            j.status = JobStatus::Done;
            j.progress = 1;
            j.figures = out.figures;
        } else {
            j.status = out.error_kind == "cancelled" ? JobStatus::Cancelled : JobStatus::Failed;
            j.error = out.error;
            j.error_kind = out.error_kind;
        }
    });
    std::lock_guard<std::mutex> lock(mutex_);
    prune_locked();
}

static Json list_files(const fs::path& root, const std::string& id) {
    Json files = Json::array();
    std::error_code ec;
    std::vector<fs::path> paths;
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (std::error_code e2; it->symlink_status(e2).type() == fs::file_type::regular)
            paths.push_back(it->path());
    std::sort(paths.begin(), paths.end());
    for (const fs::path& p : paths) {
        std::string rel = fs::relative(p, root).generic_string();
        files.push_back({{"name", rel},
                         {"size", fs::file_size(p, ec)},
                         {"url", "/api/jobs/" + id + "/files/" + rel}});
    }
    return files;
}

Json JobManager::describe_locked(const Job& j) const {
    auto secs = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
    double elapsed = j.status == JobStatus::Queued ? 0
                     : j.finished_state()          ? secs(j.finished - j.started)
                                                   : secs(Clock::now() - j.started);
    Json d = {{"id", j.id},
              {"pipeline", j.pipeline},
              {"status", to_string(j.status)},
              {"progress", j.progress},
              {"note", j.note},
              {"elapsed_s", elapsed},
              {"inputs", j.inputs},
              {"params", j.params},
              {"version", j.version}};
    if (!j.preview.is_null()) {
        d["preview"] = j.preview;
        d["preview_version"] = j.preview_version;
    }
    if (j.finished_state()) {
        d["figures"] = j.figures;
        d["files"] = list_files(j.dir / "out", j.id);
        d["log"] = j.log.size() > 4000 ? j.log.substr(j.log.size() - 4000) : j.log;
    }
    if (!j.error.empty()) {
        d["error"] = j.error;
        d["error_kind"] = j.error_kind;
    }
    return d;
}

std::optional<Json> JobManager::describe(const std::string& id) const {
    if (!valid_id(id)) return std::nullopt;
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    return describe_locked(*it->second);
}

Json JobManager::list() const {
    std::lock_guard<std::mutex> lock(mutex_);
    Json out = Json::array();
    for (const std::string& id : order_) {
        const Job& j = *jobs_.at(id);
        out.push_back({{"id", j.id},
                       {"pipeline", j.pipeline},
                       {"status", to_string(j.status)},
                       {"progress", j.progress}});
    }
    return out;
}

bool JobManager::cancel(const std::string& id) {
    if (!valid_id(id)) return false;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = jobs_.find(id);
        if (it == jobs_.end()) return false;
        Job& j = *it->second;
        j.cancel = true;
        if (j.status == JobStatus::Queued) {
            j.status = JobStatus::Cancelled;
            j.error = "cancelled";
            j.error_kind = "cancelled";
            j.started = j.finished = Clock::now();
            ++j.version;
        }
    }
    changed_.notify_all();
    return true;
}

std::optional<fs::path> JobManager::output_dir(const std::string& id) const {
    if (!valid_id(id)) return std::nullopt;
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    return it->second->dir / "out";
}

long JobManager::wait_change(const std::string& id, long version,
                             std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    auto current = [&]() -> long {
        auto it = jobs_.find(id);
        return it == jobs_.end() ? -1 : it->second->version;
    };
    changed_.wait_for(lock, timeout, [&] { return current() != version; });
    return current();
}

}  // namespace fab::server
