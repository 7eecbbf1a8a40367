#include "server/job_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>

#include "core/error.h"
#include "core/progress.h"

namespace fab::server {

namespace {

constexpr int kEventFd = 3;  // in the child

void write_all(int fd, const std::string& s) {
    size_t done = 0;
    while (done < s.size()) {
        ssize_t n = ::write(fd, s.data() + done, s.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;
        done += static_cast<size_t>(n);
    }
}

void send_event(const Json& j) {
    write_all(kEventFd, j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n");
}

// "…/jobs/<id>/in/problem.json: …" → "problem.json: …": the user knows the file by its name.
std::string without_job_dirs(std::string text, const JobContext& ctx) {
    for (const auto& dir : {ctx.input_dir, ctx.output_dir}) {
        const std::string prefix = dir.string() + "/";
        for (size_t at; !dir.empty() && (at = text.find(prefix)) != std::string::npos;)
            text.erase(at, prefix.size());
    }
    return text;
}

// The same in every string of the figures (a report's "output": ".../jobs/<id>/out/x.svg").
void strip_job_dirs(Json& j, const JobContext& ctx) {
    if (j.is_string()) {
        std::string text = j.get<std::string>();
        for (const auto& dir : {ctx.input_dir, ctx.output_dir})
            if (!dir.empty() && text == dir.string()) text = ".";
        j = without_job_dirs(text, ctx);
    } else if (j.is_structured()) {
        for (Json& v : j) strip_job_dirs(v, ctx);
    }
}

[[noreturn]] void child_main(const PipelineFn& fn, JobContext ctx, const JobLimits& limits,
                             int event_fd, int log_fd) {
    ::setpgid(0, 0);
    int devnull = ::open("/dev/null", O_RDONLY);
    ::dup2(devnull, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::dup2(event_fd, kEventFd);
    ::close_range(kEventFd + 1, ~0U, 0);  // the listening socket and other jobs' pipes
    if (limits.memory_mb > 0) {
        rlim_t bytes = static_cast<rlim_t>(limits.memory_mb) << 20;
        rlimit as{bytes, bytes};
        ::setrlimit(RLIMIT_AS, &as);
    }
    // CPU time adds up over threads: allow every core busy for the whole wall-clock limit.
    long cores = std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN));
    rlim_t cpu = static_cast<rlim_t>(limits.seconds * double(cores)) + 2;
    rlimit cpu_limit{cpu, cpu + 2};
    ::setrlimit(RLIMIT_CPU, &cpu_limit);
    // A command's live partial results (fab::send_preview) become the job's preview.
    set_preview_sink(
        [](const std::string& json) { write_all(kEventFd, "{\"preview\":" + json + "}\n"); });
    // Every fab::Progress of the pipeline (the CLI's bars) reports here, not on stderr.
    set_progress_sink([](const std::string& label, double f, const std::string& note) {
        send_event({{"progress", f}, {"note", note.empty() ? label : label + ": " + note}});
    });

    ctx.progress = [](double f, const std::string& note) {
        send_event({{"progress", f}, {"note", note}});
    };
    ctx.preview = [](const Json& p) { send_event({{"preview", p}}); };
    int code = 3;
    try {
        Json figures = fn(ctx);
        strip_job_dirs(figures, ctx);
        send_event({{"result", figures.is_null() ? Json::object() : figures}});
        code = 0;
    } catch (const InputError& e) {
        send_event({{"error", without_job_dirs(e.line(), ctx)}, {"kind", "input"}});
    } catch (const NotAvailable& e) {
        send_event({{"error", e.what()}, {"kind", "unavailable"}});
    } catch (const std::bad_alloc&) {
        send_event({{"error", "out of memory (limit " + std::to_string(limits.memory_mb) + " MB)"},
                    {"kind", "memory"}});
    } catch (const std::exception& e) {
        send_event({{"error", std::string("internal error: ") + e.what()}, {"kind", "internal"}});
    } catch (...) {
        send_event({{"error", "internal error: unknown exception"}, {"kind", "internal"}});
    }
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(code);
}

// The child's stdout/stderr, kept up to a cap.
class LogSink {
  public:
    explicit LogSink(size_t cap) : cap_(cap) {}
    void feed(const char* data, size_t n) {
        if (log.size() < cap_) log.append(data, std::min(n, cap_ - log.size()));
    }
    std::string log;

  private:
    size_t cap_;
};

void handle_event_line(const std::string& line, const RunEvents& events, RunOutcome& out,
                       bool& got_result) {
    Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return;
    if (j.contains("progress") && events.on_progress)
        events.on_progress(j["progress"].get<double>(), j.value("note", ""));
    if (j.contains("preview") && events.on_preview) events.on_preview(j["preview"]);
    if (j.contains("result")) {
        out.ok = true;
        out.figures = j["result"];
        got_result = true;
    }
    if (j.contains("error")) {
        out.ok = false;
        out.error = j.value("error", "");
        out.error_kind = j.value("kind", "internal");
        got_result = true;
    }
}

// The forked child and the read ends of its two pipes: events (JSON lines) and stderr.
struct Child {
    pid_t pid = -1;
    int events_fd = -1, stderr_fd = -1;
};

Child spawn_child(const PipelineFn& fn, const JobContext& ctx, const JobLimits& limits) {
    int ev[2], er[2];
    if (::pipe2(ev, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    if (::pipe2(er, O_CLOEXEC) != 0) {
        ::close(ev[0]);
        ::close(ev[1]);
        throw std::runtime_error("pipe failed");
    }
    std::fflush(nullptr);
    pid_t pid = ::fork();
    if (pid < 0) {
        for (int fd : {ev[0], ev[1], er[0], er[1]}) ::close(fd);
        throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    }
    if (pid == 0) child_main(fn, ctx, limits, ev[1], er[1]);
    ::setpgid(pid, pid);  // also done in the child; whichever runs first
    ::close(ev[1]);
    ::close(er[1]);
    return {pid, ev[0], er[0]};
}

struct Watch {
    bool got_result = false, timed_out = false, cancelled = false;
};

// Reads both pipes until the child closes them, handing event lines on and keeping the log;
// kills the child's process group at the deadline or when the job is cancelled.
Watch watch_child(const Child& child, const JobLimits& limits, const RunEvents& events,
                  RunOutcome& out) {
    using Clock = std::chrono::steady_clock;
    auto deadline = Clock::now() + std::chrono::duration<double>(limits.seconds);
    auto kill_child = [&] {
        ::kill(-child.pid, SIGKILL);
        ::kill(child.pid, SIGKILL);
    };
    LogSink sink(limits.log_bytes);
    std::string ev_buf;
    Watch w;
    pollfd fds[2] = {{child.events_fd, POLLIN, 0}, {child.stderr_fd, POLLIN, 0}};
    int open_fds = 2;
    char buf[8192];
    while (open_fds > 0) {
        int r = ::poll(fds, 2, 100);
        if (r < 0 && errno != EINTR) break;
        for (int k = 0; k < 2; ++k) {
            if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                ::close(fds[k].fd);
                fds[k].fd = -1;
                --open_fds;
                continue;
            }
            if (k == 1) {
                sink.feed(buf, static_cast<size_t>(n));
                continue;
            }
            ev_buf.append(buf, static_cast<size_t>(n));
            for (size_t nl; (nl = ev_buf.find('\n')) != std::string::npos;) {
                handle_event_line(ev_buf.substr(0, nl), events, out, w.got_result);
                ev_buf.erase(0, nl + 1);
            }
        }
        if (!w.timed_out && !w.cancelled && Clock::now() > deadline) {
            w.timed_out = true;
            kill_child();
        }
        if (!w.timed_out && !w.cancelled && events.cancelled && events.cancelled()) {
            w.cancelled = true;
            kill_child();
        }
    }
    for (auto& f : fds)
        if (f.fd >= 0) ::close(f.fd);
    out.log = std::move(sink.log);
    return w;
}

// Why a job that gave no result ended, from how the child exited.
void classify_ending(const Watch& w, int status, const JobLimits& limits, RunOutcome& out) {
    auto fail = [&](std::string kind, std::string msg) {
        out.ok = false;
        out.error_kind = std::move(kind);
        out.error = std::move(msg);
    };
    char secs[32];
    std::snprintf(secs, sizeof secs, "%g", limits.seconds);
    if (w.timed_out) {
        fail("timeout", std::string("time limit of ") + secs + " s exceeded");
    } else if (w.cancelled) {
        fail("cancelled", "cancelled");
    } else if (WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU) {
        fail("timeout", std::string("CPU time limit of ") + secs + " s exceeded");
    } else if (WIFSIGNALED(status)) {
        fail("crash", std::string("the job crashed (") + strsignal(WTERMSIG(status)) + ")");
    } else if (!w.got_result) {
        fail("crash", "the job ended without a result (exit code " +
                          std::to_string(WEXITSTATUS(status)) + ")");
    }
}

}  // namespace

RunOutcome run_isolated(const PipelineFn& fn, const JobContext& ctx, const JobLimits& limits,
                        const RunEvents& events) {
    RunOutcome out;
    const Child child = spawn_child(fn, ctx, limits);
    const Watch w = watch_child(child, limits, events, out);
    int status = 0;
    while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
    }
    classify_ending(w, status, limits, out);
    return out;
}

}  // namespace fab::server
