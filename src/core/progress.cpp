#include "core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>

namespace fab {

namespace {
std::atomic<ProgressMode> g_mode{ProgressMode::Auto};
ProgressSink g_sink;
}  // namespace

void set_progress_mode(ProgressMode mode) {
    g_mode = mode;
}
void set_progress_sink(ProgressSink sink) {
    g_sink = std::move(sink);
}

namespace {
PreviewSink g_preview;
}
void set_preview_sink(PreviewSink sink) {
    g_preview = std::move(sink);
}
bool preview_wanted() {
    return bool(g_preview);
}
void send_preview(const std::string& json) {
    if (g_preview) g_preview(json);
}

Progress::Progress(std::string label, long total) : label_(std::move(label)), total_(total) {
    ProgressMode m = g_mode;
    enabled_ = g_sink || m == ProgressMode::Always || (m == ProgressMode::Auto && ::isatty(2));
    start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
    finish();
}

void Progress::advance(long n) {
    done_ += n;
    draw(false);
}

void Progress::set(long done) {
    done_ = done;
    draw(false);
}

void Progress::set_note(const std::string& note) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        note_ = note;
    }
    draw(false);
}

void Progress::finish() {
    if (finished_) return;
    done_ = total_;
    draw(true);
    if (enabled_ && !g_sink) std::fputc('\n', stderr);
    finished_ = true;
}

void Progress::draw(bool force) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    auto now = std::chrono::steady_clock::now();
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    long done = done_;
    double frac = total_ > 0 ? double(done) / double(total_) : 1.0;
    if (frac > 1) frac = 1;
    if (g_sink) {
        g_sink(label_, frac, note_);
        return;
    }
    const int width = 30;
    int filled = int(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    double secs = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r%-18s [%s] %3d%% %6.1fs %s\x1b[K", label_.c_str(), bar.c_str(),
                 int(frac * 100), secs, note_.c_str());
    std::fflush(stderr);
}

double Stopwatch::now() const {
    if (clock_ == Clock::Wall)
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
            .count();
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace fab
