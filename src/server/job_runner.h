// Runs one job function in a forked child process, so that whatever it does — throw, abort on an
// assert, exhaust memory, loop forever — the server survives. The child gets an address-space
// and CPU limit (setrlimit), the parent kills it at the wall-clock limit or on cancel, and reads
// its events (progress, previews, the result) from a pipe, and its stderr as the job log. Every
// fab::Progress in the child reports through the event pipe (set_progress_sink), not as a bar.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

#include "server/pipeline.h"

namespace fab::server {

struct JobLimits {
    double seconds = 600;          // wall clock; the child also gets RLIMIT_CPU slightly above it
    size_t memory_mb = 4096;       // RLIMIT_AS of the child; 0 = unlimited
    size_t log_bytes = 256 << 10;  // kept of the child's stderr/stdout
};

struct RunEvents {
    std::function<void(double fraction, const std::string& note)> on_progress;
    std::function<void(const Json& preview)> on_preview;
    std::function<bool()> cancelled;  // polled ~10 times a second
};

struct RunOutcome {
    bool ok = false;
    Json figures = Json::object();
    std::string error;       // one line for the user when !ok
    std::string error_kind;  // input, unavailable, memory, internal, timeout, crash, cancelled
    std::string log;         // the child's stderr/stdout (capped)
};

// ctx carries params, dirs and run_command; progress/preview are set up inside the child.
RunOutcome run_isolated(const PipelineFn& fn, const JobContext& ctx, const JobLimits& limits,
                        const RunEvents& events);

}  // namespace fab::server
