#include "server/server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "server/security.h"

#ifndef FABSYNTH_VERSION
#define FABSYNTH_VERSION "dev"
#endif

namespace fab::server {

namespace fs = std::filesystem;

fs::path default_web_dir() {
    return FABSYNTH_WEB_DIR;
}
fs::path default_examples_dir() {
    return FABSYNTH_EXAMPLES_DIR;
}

void validate(const ServerOptions& o) {
    if (o.port < 0 || o.port > 65535) throw InputError("", "--port must be in 0..65535");
    if (!is_loopback_address(o.host) && o.token.empty())
        throw InputError("", "--host " + o.host +
                                 " exposes the server beyond this machine: also give --token T "
                                 "(every request must then carry it)");
    if (!o.token.empty() && o.token.size() < 8)
        throw InputError("", "--token must have at least 8 characters");
    if (o.max_body_mb < 1) throw InputError("", "--max-body must be at least 1 (MB)");
    if (o.jobs.limits.seconds <= 0) throw InputError("", "--job-seconds must be positive");
    if (o.jobs.keep_jobs < 1) throw InputError("", "--keep-jobs must be at least 1");
}

namespace {

void send_json(httplib::Response& res, int status, const Json& body) {
    res.status = status;
    res.set_header("Cache-Control", "no-store");
    res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
    send_json(res, status, {{"error", message}});
}

std::string cookie_value(const httplib::Request& req, const std::string& name) {
    std::string cookies = req.get_header_value("Cookie");
    size_t pos = 0;
    while (pos < cookies.size()) {
        size_t end = cookies.find(';', pos);
        if (end == std::string::npos) end = cookies.size();
        std::string kv = cookies.substr(pos, end - pos);
        kv.erase(0, kv.find_first_not_of(' '));
        if (kv.rfind(name + "=", 0) == 0) return kv.substr(name.size() + 1);
        pos = end + 1;
    }
    return "";
}

const char* mime_for(const fs::path& p) {
    std::string ext = p.extension().string();
    if (ext == ".png") return "image/png";
    if (ext == ".svg") return "image/svg+xml";
    if (ext == ".json") return "application/json";
    if (ext == ".txt" || ext == ".csv" || ext == ".gcode" || ext == ".dxf") return "text/plain";
    return "application/octet-stream";
}

std::string not_in_build(const std::string& pipeline) {
    return "'" + pipeline + "' is not in this build";
}

// httplib's ThreadPool has a fixed number of threads, each held by one connection until that
// connection times out, so a few idle or slow clients stall everyone else. This pool starts a
// thread whenever no thread is free, up to `max` (then connections wait their turn).
class ElasticPool : public httplib::TaskQueue {
  public:
    explicit ElasticPool(size_t max) : max_(std::max<size_t>(2, max)) {}
    ~ElasticPool() override { shutdown(); }

    void enqueue(std::function<void()> fn) override {
        std::lock_guard<std::mutex> lock(mutex_);
        tasks_.push_back(std::move(fn));
        if (tasks_.size() > idle_ && threads_.size() < max_)
            threads_.emplace_back([this] { loop(); });
        else
            cv_.notify_one();
    }
    void shutdown() override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stopping_ = true;
        }
        cv_.notify_all();
        for (std::thread& t : threads_)
            if (t.joinable()) t.join();
    }

  private:
    void loop() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            ++idle_;
            cv_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
            --idle_;
            if (tasks_.empty()) return;  // stopping and nothing left to do
            std::function<void()> fn = std::move(tasks_.front());
            tasks_.pop_front();
            lock.unlock();
            fn();
            lock.lock();
        }
    }
    size_t max_, idle_ = 0;
    bool stopping_ = false;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<std::function<void()>> tasks_;
    std::vector<std::thread> threads_;
};

// httplib sets SO_REUSEPORT on the listening socket, so a second server on a port in use starts
// without error and the kernel splits the connections between the two. SO_REUSEADDR alone still
// allows a restart while old connections linger in TIME_WAIT, but refuses a port in use.
void listening_socket_options(socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
}

// A request body read through httplib's ContentReader, so that the limit holds whatever the
// framing: httplib itself caps only bodies with a Content-Length.
struct Body {
    std::string text;
    httplib::MultipartFormDataItems parts;
};

Body read_body(const httplib::Request& req, const httplib::ContentReader& reader, size_t max) {
    const size_t max_parts = 64;
    Body body;
    size_t total = 0;
    bool too_large = false, too_many = false;
    auto count = [&](size_t n) {
        total += n;
        too_large = too_large || total > max;
        return !too_large;
    };
    bool ok = false;
    if (req.is_multipart_form_data()) {
        ok = reader(
            [&](const httplib::MultipartFormData& part) {
                too_many = body.parts.size() >= max_parts;
                if (!too_many) body.parts.push_back(part);
                return !too_many;
            },
            [&](const char* data, size_t n) {
                if (!count(n)) return false;
                body.parts.back().content.append(data, n);
                return true;
            });
    } else {
        ok = reader([&](const char* data, size_t n) {
            if (!count(n)) return false;
            body.text.append(data, n);
            return true;
        });
    }
    too_large = too_large ||
                std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > max;
    if (too_large)
        throw RequestError(413, "request body too large (more than " + std::to_string(max >> 20) +
                                    " MB, see --max-body)");
    if (too_many)
        throw RequestError(413, "more than " + std::to_string(max_parts) + " form fields");
    if (!ok) throw RequestError(400, "the request body could not be read (cut short?)");
    return body;
}

// "[json.exception.out_of_range.406] number overflow parsing '1e999'" → the part after "] ".
std::string json_message(const Json::exception& e) {
    std::string what = e.what();
    size_t at = what.find("] ");
    return at == std::string::npos ? what : what.substr(at + 2);
}

}  // namespace

struct Server::Impl {
    Impl(const Registry& r, ServerOptions o)
        : registry(r),
          options(std::move(o)),
          policy(options.host, options.port),
          manager(r, options.jobs) {}

    const Registry& registry;
    ServerOptions options;
    HostPolicy policy;
    JobManager manager;
    httplib::Server http;
    std::string csrf = random_hex(16);
    int bound_port = -1;
    std::atomic<bool> in_run{false}, stop_requested{false};
    std::mutex listeners_mutex;
    std::map<std::string, size_t> listeners;  // event streams open per job
    size_t listeners_total = 0;

    // The token in a header a page cannot set cross-site (Authorization: Bearer, X-Fabsynth-Token).
    bool header_token_ok(const httplib::Request& req) const {
        if (options.token.empty()) return false;
        std::string auth = req.get_header_value("Authorization");
        const std::string bearer = "Bearer ";
        if (auth.rfind(bearer, 0) == 0 &&
            constant_time_equal(auth.substr(bearer.size()), options.token))
            return true;
        return req.has_header("X-Fabsynth-Token") &&
               constant_time_equal(req.get_header_value("X-Fabsynth-Token"), options.token);
    }

    bool token_ok(const httplib::Request& req) const {
        if (options.token.empty() || header_token_ok(req)) return true;
        std::string cookie = cookie_value(req, "fabsynth_token");
        return !cookie.empty() && constant_time_equal(cookie, options.token);
    }

    // Refuses, before httplib reads any body, what it would read without limit or wait for:
    // methods we do not serve (PUT/PATCH/DELETE bodies would be read whole), a POST without
    // Content-Length nor chunked framing (read until the client hangs up). A Content-Length
    // over --max-body is httplib's: it discards that many bytes and answers 413.
    bool framing_refused(const httplib::Request& req, httplib::Response& res) const {
        bool known = req.method == "GET" || req.method == "HEAD" || req.method == "OPTIONS" ||
                     req.method == "POST";
        if (!known) {
            send_error(res, 405, "method " + req.method + " is not served");
        } else if (req.method != "POST") {
            return false;
        } else if (req.has_header("Transfer-Encoding")) {
            if (req.get_header_value("Transfer-Encoding") == "chunked") return false;
            send_error(res, 501,
                       "Transfer-Encoding '" + req.get_header_value("Transfer-Encoding") +
                           "' is not supported (send chunked or a Content-Length)");
        } else if (!req.has_header("Content-Length")) {
            send_error(res, 411, "a POST needs a Content-Length header (or chunked encoding)");
        } else {
            return false;
        }
        res.set_header("Connection", "close");
        return true;
    }

    httplib::Server::HandlerResponse guard(const httplib::Request& req, httplib::Response& res) {
        using HR = httplib::Server::HandlerResponse;
        if (framing_refused(req, res)) return HR::Handled;
        if (!policy.host_allowed(req.get_header_value("Host"))) {
            send_error(res, 403,
                       "Host header '" + req.get_header_value("Host") +
                           "' does not name this server (DNS rebinding protection)");
            return HR::Handled;
        }
        if (!policy.origin_allowed(req.get_header_value("Origin"))) {
            send_error(
                res, 403,
                "cross-origin request from '" + req.get_header_value("Origin") + "' refused");
            return HR::Handled;
        }
        if (!token_ok(req)) {
            if (req.method == "GET" && req.has_param("token") &&
                constant_time_equal(req.get_param_value("token"), options.token)) {
                res.set_header("Set-Cookie", "fabsynth_token=" + options.token +
                                                 "; Path=/; HttpOnly; SameSite=Strict");
                res.set_redirect(req.path, 303);
                return HR::Handled;
            }
            send_error(res, 401,
                       "this server needs its token (open /?token=T once, or send "
                       "'Authorization: Bearer T')");
            return HR::Handled;
        }
        bool safe = req.method == "GET" || req.method == "HEAD" || req.method == "OPTIONS";
        if (!safe) {
            // A browser sends the cookie by itself; only a valid token in a header proves that
            // the request does not come from another site's page.
            if (!header_token_ok(req) &&
                !constant_time_equal(req.get_header_value("X-CSRF-Token"), csrf)) {
                send_error(res, 403,
                           "missing or wrong X-CSRF-Token header (GET /api/session gives it)");
                return HR::Handled;
            }
        }
        return HR::Unhandled;
    }

    // Every bundled example in the folders of a pipeline's example files (for the tab's menu).
    Json examples_beside(const std::vector<std::string>& files) const {
        std::set<std::string> dirs, found;
        for (const std::string& f : files) dirs.insert(fs::path(f).parent_path().generic_string());
        for (const std::string& d : dirs) {
            std::error_code ec;
            for (const auto& e : fs::directory_iterator(options.jobs.examples_dir / d, ec))
                if (e.is_regular_file() && e.path().extension() != ".py")
                    found.insert((fs::path(d) / e.path().filename()).generic_string());
        }
        return Json(std::vector<std::string>(found.begin(), found.end()));
    }

    Json pipelines_json() const {
        Json available = Json::array();
        for (const auto& [name, p] : registry.all())
            available.push_back({{"name", name},
                                 {"title", p.title},
                                 {"example_params", p.example_params},
                                 {"example_files", p.example_files},
                                 {"examples", examples_beside(p.example_files)}});
        Json missing = Json::object();
        for (const std::string& name : known_pipelines())
            if (!registry.find(name)) missing[name] = not_in_build(name);
        return {{"available", available}, {"known", known_pipelines()}, {"missing", missing}};
    }

    void submit(const httplib::Request& req, httplib::Response& res,
                const httplib::ContentReader& reader, const std::string& pipeline) {
        if (!registry.find(pipeline)) {
            bool known = std::find(known_pipelines().begin(), known_pipelines().end(), pipeline) !=
                         known_pipelines().end();
            send_error(res, 404,
                       known ? not_in_build(pipeline) : "no pipeline named '" + pipeline + "'");
            return;
        }
        Json params = Json::object();
        bool example = false;
        std::vector<Upload> uploads;
        Body body_in = read_body(req, reader, options.max_body_mb << 20);
        if (req.is_multipart_form_data()) {
            for (const auto& part : body_in.parts) {
                const std::string& field = part.name;
                if (!part.filename.empty()) {
                    uploads.push_back({part.filename, part.content});
                } else if (field == "params") {
                    params = parse_body_json(part.content, "the 'params' field");
                } else if (field == "example") {
                    example = part.content == "1" || part.content == "true";
                }
            }
        } else {
            std::string type = req.get_header_value("Content-Type");
            if (type.rfind("application/json", 0) != 0)
                throw RequestError(
                    415, "send application/json or multipart/form-data, not '" + type + "'");
            Json body = parse_body_json(body_in.text, "the request body");
            if (!body.is_object())
                throw RequestError(400, "the request body must be a JSON object");
            if (body.contains("params")) params = body["params"];
            if (body.contains("example")) {
                if (!body["example"].is_boolean())
                    throw RequestError(400, "'example' must be true or false");
                example = body["example"].get<bool>();
            }
        }
        std::string id = manager.submit(pipeline, params, uploads, example);
        if (options.log_requests)
            std::fprintf(stderr, "serve: job %s (%s) queued\n", id.c_str(), pipeline.c_str());
        send_json(res, 202, {{"id", id}, {"status", "queued"}, {"url", "/api/jobs/" + id}});
    }

    Json parse_body_json(const std::string& text, const std::string& what) const {
        if (text.empty()) throw RequestError(400, what + " is empty");
        if (auto problem =
                json_shape_problem(text, options.max_json_depth, options.max_json_kb << 10))
            throw RequestError(400, what + " " + *problem);
        try {
            return Json::parse(text);
        } catch (const Json::parse_error& e) {
            throw RequestError(
                400, what + " is not valid JSON (error at byte " + std::to_string(e.byte) + ")");
        } catch (const Json::out_of_range& e) {  // 1e999: no double holds it
            throw RequestError(
                400, what + " has a number too large for a double (" + json_message(e) + ")");
        }
    }

    void send_file(const httplib::Request& req, httplib::Response& res, const std::string& id,
                   const std::string& rel) {
        auto dir = manager.output_dir(id);
        if (!dir) throw RequestError(404, "no job " + id);
        auto path = resolve_inside(*dir, rel);
        std::error_code ec;
        if (!path || !fs::is_regular_file(*path, ec))
            throw RequestError(404, "no output file '" + rel + "'");
        std::string bytes;
        try {
            bytes = fab::read_file(path->string());
        } catch (const InputError&) {
            throw RequestError(404, "cannot read '" + rel + "'");
        }
        res.set_header("Cache-Control", "no-store");
        if (req.has_param("download"))
            res.set_header("Content-Disposition",
                           "attachment; filename=\"" + path->filename().string() + "\"");
        res.set_content(bytes, mime_for(*path));
    }

    // One more event-stream listener on job `id`, or a 429 when the job or the server has its
    // share (each listener holds a connection and a thread until the job ends).
    void take_listener_slot(const std::string& id) {
        std::lock_guard<std::mutex> lock(listeners_mutex);
        size_t& mine = listeners[id];
        if (mine >= options.max_listeners_per_job || listeners_total >= options.max_listeners) {
            if (mine == 0) listeners.erase(id);
            throw RequestError(429, "too many event-stream listeners (" +
                                        std::to_string(options.max_listeners_per_job) +
                                        " per job); poll /api/jobs/" + id + " instead");
        }
        ++mine;
        ++listeners_total;
    }
    void release_listener_slot(const std::string& id) {
        std::lock_guard<std::mutex> lock(listeners_mutex);
        if (--listeners[id] == 0) listeners.erase(id);
        --listeners_total;
    }

    void events(httplib::Response& res, const std::string& id) {
        if (!manager.describe(id)) throw RequestError(404, "no job " + id);
        take_listener_slot(id);
        auto version = std::make_shared<long>(-2), preview_sent = std::make_shared<long>(-1);
        res.set_header("Cache-Control", "no-store");
        res.set_chunked_content_provider(
            "text/event-stream",
            [this, id, version, preview_sent](size_t, httplib::DataSink& sink) {
                if (*version != -2) {
                    long now = manager.wait_change(id, *version, std::chrono::seconds(2));
                    if (now == *version) {  // a comment line: finds a client that has gone
                        static const std::string beat = ": still running\n\n";
                        return sink.write(beat.data(), beat.size());
                    }
                }
                auto d = manager.describe(id);
                if (!d) {
                    sink.done();
                    return true;
                }
                *version = (*d)["version"].get<long>();
                // Only what a listener has not had yet: params never (GET /api/jobs/ID has them),
                // the preview (densities, frames) when it is new, not with every progress step.
                d->erase("params");
                long preview = d->value("preview_version", -1L);
                if (preview == *preview_sent) d->erase("preview");
                *preview_sent = preview;
                std::string msg =
                    "data: " + d->dump(-1, ' ', false, Json::error_handler_t::replace) + "\n\n";
                if (!sink.write(msg.data(), msg.size())) return false;
                std::string status = (*d)["status"];
                if (status != "queued" && status != "running") sink.done();
                return true;
            },
            [this, id](bool) { release_listener_slot(id); });
    }

    // Runs a handler, turning RequestError into its status and anything else into 500.
    template <class F>
    static void answer(httplib::Response& res, F&& f) {
        try {
            f();
        } catch (const RequestError& e) {
            send_error(res, e.status, e.what());
            if (e.status == 413) res.set_header("Connection", "close");  // the rest is unread
        } catch (const InputError& e) {
            send_error(res, 400, e.line());
        } catch (const std::exception& e) {
            send_error(res, 500, std::string("internal error: ") + e.what());
        }
    }
    template <class F>
    httplib::Server::Handler wrap(F f) {
        return [f](const httplib::Request& req, httplib::Response& res) {
            answer(res, [&] { f(req, res); });
        };
    }
    // POST handlers read the body themselves (read_body), so that its limit holds when chunked.
    template <class F>
    httplib::Server::HandlerWithContentReader wrap_post(F f) {
        return [f](const httplib::Request& req, httplib::Response& res,
                   const httplib::ContentReader& reader) {
            answer(res, [&] { f(req, res, reader); });
        };
    }

    void routes() {
        http.Get("/api/session", wrap([this](const httplib::Request&, httplib::Response& res) {
                     Json j = pipelines_json();
                     j["csrf"] = csrf;
                     j["version"] = FABSYNTH_VERSION;
                     j["limits"] = {{"max_body_mb", options.max_body_mb},
                                    {"job_seconds", options.jobs.limits.seconds},
                                    {"job_memory_mb", options.jobs.limits.memory_mb}};
                     send_json(res, 200, j);
                 }));
        http.Get("/api/pipelines", wrap([this](const httplib::Request&, httplib::Response& res) {
                     send_json(res, 200, pipelines_json());
                 }));
        http.Get(
            R"(/api/examples/(.+))",
            wrap([this](const httplib::Request& req, httplib::Response& res) {
                auto path = resolve_inside(options.jobs.examples_dir, std::string(req.matches[1]));
                std::error_code ec;
                if (!path || !fs::is_regular_file(*path, ec))
                    throw RequestError(404, "no example '" + std::string(req.matches[1]) + "'");
                res.set_content(fab::read_file(path->string()), mime_for(*path));
            }));
        http.Get("/api/jobs", wrap([this](const httplib::Request&, httplib::Response& res) {
                     send_json(res, 200, {{"jobs", manager.list()}});
                 }));
        http.Get(R"(/api/jobs/([^/]+))",
                 wrap([this](const httplib::Request& req, httplib::Response& res) {
                     auto d = manager.describe(req.matches[1]);
                     if (!d) throw RequestError(404, "no job " + std::string(req.matches[1]));
                     send_json(res, 200, *d);
                 }));
        http.Get(R"(/api/jobs/([^/]+)/events)",
                 wrap([this](const httplib::Request& req, httplib::Response& res) {
                     events(res, req.matches[1]);
                 }));
        http.Get(R"(/api/jobs/([^/]+)/files/(.+))",
                 wrap([this](const httplib::Request& req, httplib::Response& res) {
                     send_file(req, res, req.matches[1], req.matches[2]);
                 }));
        post_routes();
        error_handlers();
    }

    // Every POST reads its body through read_body (the cap holds for chunked bodies), the
    // catch-all too: httplib would otherwise read an unrouted POST's body whole.
    void post_routes() {
        using Reader = httplib::ContentReader;
        http.Post(R"(/api/jobs/([^/]+)/cancel)",
                  wrap_post([this](const httplib::Request& req, httplib::Response& res,
                                   const Reader& reader) {
                      read_body(req, reader, options.max_body_mb << 20);
                      if (!manager.cancel(req.matches[1]))
                          throw RequestError(404, "no job " + std::string(req.matches[1]));
                      send_json(res, 200, *manager.describe(req.matches[1]));
                  }));
        http.Post(
            R"(/api/([a-z0-9-]+))",
            wrap_post([this](const httplib::Request& req, httplib::Response& res,
                             const Reader& reader) { submit(req, res, reader, req.matches[1]); }));
        http.Post(R"(.*)", wrap_post([this](const httplib::Request& req, httplib::Response& res,
                                            const Reader& reader) {
                      read_body(req, reader, options.max_body_mb << 20);
                      send_error(res, 404, "not found: " + req.path);
                  }));
    }

    void error_handlers() {
        http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
            if (!res.body.empty()) return;
            std::string msg = res.status == 413   ? "request body too large"
                              : res.status == 404 ? "not found: " + req.path
                                                  : "HTTP " + std::to_string(res.status);
            send_error(res, res.status, msg);
        });
        http.set_exception_handler(
            [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
                std::string what = "unknown";
                try {
                    std::rethrow_exception(ep);
                } catch (const std::exception& e) {
                    what = e.what();
                } catch (...) {
                }
                send_error(res, 500, "internal error: " + what);
            });
    }
};

Server::Server(const Registry& registry, ServerOptions options) {
    validate(options);
    impl_ = std::make_unique<Impl>(registry, std::move(options));
    Impl& s = *impl_;
    s.http.new_task_queue = [n = s.options.http_threads] { return new ElasticPool(size_t(n)); };
    s.http.set_socket_options(listening_socket_options);
    s.http.set_payload_max_length(s.options.max_body_mb << 20);
    s.http.set_read_timeout(s.options.idle_seconds);
    s.http.set_write_timeout(s.options.idle_seconds);
    s.http.set_keep_alive_timeout(s.options.idle_seconds);
    s.http.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                                {"X-Frame-Options", "DENY"},
                                {"Referrer-Policy", "no-referrer"},
                                {"Content-Security-Policy",
                                 "default-src 'self'; img-src 'self' data: blob:; style-src 'self' "
                                 "'unsafe-inline'; frame-ancestors 'none'; base-uri 'none'; "
                                 "form-action 'self'"}});
    s.http.set_pre_routing_handler(
        [&s](const httplib::Request& req, httplib::Response& res) { return s.guard(req, res); });
    if (s.options.log_requests)
        s.http.set_logger([](const httplib::Request& req, const httplib::Response& res) {
            std::fprintf(stderr, "serve: %s %s -> %d\n", req.method.c_str(), req.path.c_str(),
                         res.status);
        });
    s.routes();
    if (!s.options.web_dir.empty() && !s.http.set_mount_point("/", s.options.web_dir.string()))
        throw InputError(s.options.web_dir.string(), "web directory not found");
}

Server::~Server() {
    stop();
}

int Server::bind() {
    Impl& s = *impl_;
    int port = s.options.port == 0
                   ? s.http.bind_to_any_port(s.options.host)
                   : (s.http.bind_to_port(s.options.host, s.options.port) ? s.options.port : -1);
    if (port < 0)
        throw std::runtime_error("cannot listen on " + s.options.host + ":" +
                                 std::to_string(s.options.port) +
                                 " (in use, or not an address of this machine)");
    s.bound_port = port;
    s.policy = HostPolicy(s.options.host, port);
    return port;
}

void Server::run() {
    impl_->in_run = true;
    if (!impl_->stop_requested) impl_->http.listen_after_bind();
    impl_->in_run = false;
}

// stop() may come before run() has started listening (a test tearing down at once): wait until
// the listener is up, or run() is not going to start it, then stop it.
void Server::stop() {
    if (!impl_) return;
    impl_->stop_requested = true;
    while (impl_->in_run && !impl_->http.is_running())
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    impl_->http.stop();
}
const std::string& Server::csrf_token() const {
    return impl_->csrf;
}
JobManager& Server::jobs() {
    return impl_->manager;
}

}  // namespace fab::server
