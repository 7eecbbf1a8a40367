// A progress bar on stderr for long runs. Shown only when stderr is a terminal, or when
// forced with --progress; --quiet silences it. Thread-safe updates.
#pragma once
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>

namespace fab {

enum class ProgressMode { Auto, Always, Never };
void set_progress_mode(ProgressMode mode);  // the CLI sets it once from --progress/--quiet

// Where every bar reports instead of stderr, whatever the mode (the server's job processes pass
// progress on as events): label, fraction done, note; at most every 100 ms per bar and once when
// it finishes. Set once before any Progress exists; an empty sink restores the bars.
using ProgressSink =
    std::function<void(const std::string& label, double fraction, const std::string& note)>;
void set_progress_sink(ProgressSink sink);

// Partial results for a live view, as JSON text (e.g. topopt's densities every few iterations):
// the server's job processes pass them on to the page. Without a sink commands skip building
// them (preview_wanted() is false) and send_preview does nothing.
using PreviewSink = std::function<void(const std::string& json)>;
void set_preview_sink(PreviewSink sink);
bool preview_wanted();
void send_preview(const std::string& json);

class Progress {
  public:
    Progress(std::string label, long total);
    ~Progress();  // finishes the line
    void advance(long n = 1);
    void set(long done);
    void set_note(const std::string& note);  // e.g. "compliance 203.19"
    void finish();

  private:
    void draw(bool force);
    std::string label_, note_;
    long total_;
    std::atomic<long> done_{0};
    bool enabled_, finished_ = false;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point start_, last_draw_;
};

// Stage timer: `Stopwatch sw; ...; report["seconds"]["slice"] = sw.seconds();`. On the wall
// clock, or on the calling thread's CPU time where a bound must not depend on the machine's load.
class Stopwatch {
  public:
    enum class Clock { Wall, ThreadCpu };
    Stopwatch() { reset(); }
    explicit Stopwatch(Clock clock) : clock_(clock) { reset(); }
    double seconds() const { return now() - start_; }
    void reset() { start_ = now(); }

  private:
    double now() const;
    Clock clock_ = Clock::Wall;
    double start_ = 0;
};

}  // namespace fab
