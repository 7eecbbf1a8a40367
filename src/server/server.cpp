#include "server/server.h"

#include <httplib.h>

#include <atomic>
#include <cstdio>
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

    bool token_ok(const httplib::Request& req) const {
        if (options.token.empty()) return true;
        std::string auth = req.get_header_value("Authorization");
        const std::string bearer = "Bearer ";
        if (auth.rfind(bearer, 0) == 0 &&
            constant_time_equal(auth.substr(bearer.size()), options.token))
            return true;
        if (req.has_header("X-Fabsynth-Token") &&
            constant_time_equal(req.get_header_value("X-Fabsynth-Token"), options.token))
            return true;
        std::string cookie = cookie_value(req, "fabsynth_token");
        return !cookie.empty() && constant_time_equal(cookie, options.token);
    }

    httplib::Server::HandlerResponse guard(const httplib::Request& req, httplib::Response& res) {
        using HR = httplib::Server::HandlerResponse;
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
            bool bearer = !options.token.empty() && req.has_header("Authorization");
            if (!bearer && !constant_time_equal(req.get_header_value("X-CSRF-Token"), csrf)) {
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

    void submit(const httplib::Request& req, httplib::Response& res, const std::string& pipeline) {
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
        if (req.is_multipart_form_data()) {
            for (const auto& [field, part] : req.files) {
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
            Json body = parse_body_json(req.body, "the request body");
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

    static Json parse_body_json(const std::string& text, const std::string& what) {
        if (text.empty()) throw RequestError(400, what + " is empty");
        try {
            return Json::parse(text);
        } catch (const Json::parse_error& e) {
            throw RequestError(
                400, what + " is not valid JSON (error at byte " + std::to_string(e.byte) + ")");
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

    void events(httplib::Response& res, const std::string& id) {
        if (!manager.describe(id)) throw RequestError(404, "no job " + id);
        auto version = std::make_shared<long>(-2);
        res.set_header("Cache-Control", "no-store");
        res.set_chunked_content_provider(
            "text/event-stream", [this, id, version](size_t, httplib::DataSink& sink) {
                if (*version != -2)
                    *version = manager.wait_change(id, *version, std::chrono::seconds(10));
                auto d = manager.describe(id);
                if (!d) {
                    sink.done();
                    return true;
                }
                *version = (*d)["version"].get<long>();
                std::string msg =
                    "data: " + d->dump(-1, ' ', false, Json::error_handler_t::replace) + "\n\n";
                if (!sink.write(msg.data(), msg.size())) return false;
                std::string status = (*d)["status"];
                if (status != "queued" && status != "running") sink.done();
                return true;
            });
    }

    // Runs a handler, turning RequestError into its status and anything else into 500.
    template <class F>
    httplib::Server::Handler wrap(F f) {
        return [f](const httplib::Request& req, httplib::Response& res) {
            try {
                f(req, res);
            } catch (const RequestError& e) {
                send_error(res, e.status, e.what());
            } catch (const InputError& e) {
                send_error(res, 400, e.line());
            } catch (const std::exception& e) {
                send_error(res, 500, std::string("internal error: ") + e.what());
            }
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
        http.Post(R"(/api/jobs/([^/]+)/cancel)",
                  wrap([this](const httplib::Request& req, httplib::Response& res) {
                      if (!manager.cancel(req.matches[1]))
                          throw RequestError(404, "no job " + std::string(req.matches[1]));
                      send_json(res, 200, *manager.describe(req.matches[1]));
                  }));
        http.Post(R"(/api/([a-z0-9-]+))",
                  wrap([this](const httplib::Request& req, httplib::Response& res) {
                      submit(req, res, req.matches[1]);
                  }));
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
    s.http.new_task_queue = [n = s.options.http_threads] {
        return new httplib::ThreadPool(std::max(2, n));
    };
    s.http.set_payload_max_length(s.options.max_body_mb << 20);
    s.http.set_read_timeout(30);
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
