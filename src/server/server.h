// `fabsynth serve`: the HTTP front of the job manager and the static web app.
//
//   GET  /api/session               CSRF token, version, the pipelines of this build
//   GET  /api/pipelines             the same list with example parameters
//   GET  /api/examples/PATH         a bundled example file (examples/PATH)
//   POST /api/<pipeline>            start a job: JSON {"params":{…},"example":bool} or
//                                   multipart/form-data (a "params" field + file parts)
//   GET  /api/jobs, /api/jobs/ID    status, progress, preview, figures, files
//   GET  /api/jobs/ID/events        the same as Server-Sent Events until the job ends
//   GET  /api/jobs/ID/files/PATH    an output file (?download=1 for an attachment)
//   POST /api/jobs/ID/cancel
//
// Safety (DESIGN.md "The local server"): loopback bind by default; a non-loopback bind needs a
// token on every request (Bearer header, X-Fabsynth-Token, the cookie set by /?token=T),
// compared in constant time; Host and Origin must name the bound address; POSTs need the
// X-CSRF-Token from /api/session (only a valid bearer token stands in for it); bodies capped,
// chunked ones too, and JSON checked for size and depth before it is parsed; idle connections
// time out, every connection gets a thread of its own (up to http_threads) so slow clients do
// not stall others; event streams are capped per job; jobs isolated in child processes.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "server/job_manager.h"
#include "server/pipeline.h"

namespace fab::server {

struct ServerOptions {
    std::string host = "127.0.0.1";
    int port = 8080;  // 0: an ephemeral port (tests)
    std::string token;
    size_t max_body_mb = 64;           // every request body, chunked ones too
    size_t max_json_kb = 8 << 10;      // a JSON body or "params" field, checked before parsing
    size_t max_json_depth = 64;        // arrays and objects inside one another
    std::filesystem::path web_dir;     // static files; empty: API only
    int http_threads = 128;            // at most; started when every thread is busy
    int idle_seconds = 5;              // a connection silent this long (headers, body, keep-alive)
    size_t max_listeners_per_job = 4;  // GET /api/jobs/ID/events at once, beyond: 429
    size_t max_listeners = 32;
    bool log_requests = false;
    JobManagerOptions jobs;
};

// Throws InputError when the options are unsafe or invalid (e.g. 0.0.0.0 without --token).
void validate(const ServerOptions& options);

class Server {
  public:
    Server(const Registry& registry, ServerOptions options);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    int bind();  // returns the bound port; throws std::runtime_error when the port is taken
    void run();  // serves until stop(); call after bind()
    void stop();
    const std::string& csrf_token() const;
    JobManager& jobs();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

std::filesystem::path default_web_dir();       // the source tree's web/ (compiled in)
std::filesystem::path default_examples_dir();  // the source tree's examples/

}  // namespace fab::server
