// Hostile requests against a real server on a loopback port: each test sends what a broken or
// malicious client would (deep JSON, huge numbers, chunked floods, half-open connections, idle
// event streams, symlinks in a job) and checks that the server refuses it and keeps answering.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "server/security.h"
#include "server/server.h"

using namespace fab::server;
using fab::Json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

Registry hostile_registry() {
    Registry r;
    r.add({"echo",
           "Echo",
           [](JobContext& c) {
               std::ofstream(c.output("echo.txt")) << c.params.dump();
               return Json{{"inputs", c.inputs.size()}};
           },
           {},
           {}});
    // A job that links its output folder to files outside it (a pipeline bug, or a crafted one).
    r.add({"link",
           "Link",
           [](JobContext& c) {
               fs::path secret = c.output_dir.parent_path().parent_path() / "secret.txt";
               std::ofstream(secret) << "not for the client";
               fs::create_symlink(secret, c.output("leak.txt"));
               fs::create_directory_symlink("/etc", c.output("etc"));
               std::ofstream(c.output("real.txt")) << "ok";
               return Json::object();
           },
           {},
           {}});
    r.add({"sleepy",
           "Sleepy",
           [](JobContext&) -> Json {
               std::this_thread::sleep_for(std::chrono::seconds(20));
               return {};
           },
           {},
           {}});
    return r;
}

// A TCP connection to 127.0.0.1:port that the test writes raw bytes to.
class RawSocket {
  public:
    explicit RawSocket(int port) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
            ::close(fd_);
            fd_ = -1;
        }
    }
    ~RawSocket() {
        if (fd_ >= 0) ::close(fd_);
    }
    RawSocket(const RawSocket&) = delete;
    RawSocket& operator=(const RawSocket&) = delete;
    bool ok() const { return fd_ >= 0; }
    bool send(const std::string& s) {
        return fd_ >= 0 && ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == ssize_t(s.size());
    }
    // What arrives within `timeout_s` (stops at the end of the response head when `head_only`).
    std::string receive(double timeout_s, bool head_only = true) {
        std::string got;
        auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
        while (Clock::now() < until) {
            pollfd p{fd_, POLLIN, 0};
            if (::poll(&p, 1, 50) <= 0) continue;
            char buf[4096];
            ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
            if (n <= 0) break;
            got.append(buf, size_t(n));
            if (head_only && got.find("\r\n\r\n") != std::string::npos) break;
        }
        return got;
    }

  private:
    int fd_ = -1;
};

int status_of(const std::string& response) {
    if (response.rfind("HTTP/1.1 ", 0) != 0) return -1;
    return std::atoi(response.c_str() + 9);
}

class HostileTest : public ::testing::Test {
  protected:
    void SetUp() override { start(); }
    void TearDown() override { shutdown(); }

    void start(std::function<void(ServerOptions&)> tweak = {}, bool keep_workdir = false) {
        shutdown(keep_workdir);
        if (!keep_workdir) workdir = fs::temp_directory_path() / ("fab_hostile_" + random_hex(4));
        ServerOptions o;
        o.port = 0;
        o.max_body_mb = 1;
        o.jobs.workdir = workdir;
        o.jobs.workers = 2;
        o.jobs.limits.seconds = 30;
        if (tweak) tweak(o);
        server = std::make_unique<Server>(registry, o);
        port = server->bind();
        thread = std::thread([this] { server->run(); });
        client = std::make_unique<httplib::Client>("127.0.0.1", port);
        client->set_read_timeout(5);
    }
    void shutdown(bool keep_workdir = false) {
        if (!server) return;
        server->stop();
        thread.join();
        server.reset();
        if (!keep_workdir) fs::remove_all(workdir);
    }
    httplib::Headers csrf() const { return {{"X-CSRF-Token", server->csrf_token()}}; }
    std::string host() const { return "127.0.0.1:" + std::to_string(port); }

    httplib::Result post_json(const std::string& path, const std::string& body) {
        return client->Post(path.c_str(), csrf(), body, "application/json");
    }
    std::string submit(const std::string& pipeline, const Json& params) {
        auto r = post_json("/api/" + pipeline, Json{{"params", params}}.dump());
        if (!r || r->status != 202) return "";
        return Json::parse(r->body).value("id", "");
    }
    Json wait_finished(const std::string& id) {
        for (int i = 0; i < 400; ++i) {
            auto r = client->Get(("/api/jobs/" + id).c_str());
            if (!r || r->status != 200) return Json();
            Json j = Json::parse(r->body);
            if (j["status"] != "queued" && j["status"] != "running") return j;
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
        }
        return Json();
    }
    size_t job_folders() const {
        size_t n = 0;
        std::error_code ec;
        for (auto it = fs::directory_iterator(workdir / "jobs", ec); !ec && it != fs::end(it);
             it.increment(ec))
            ++n;
        return n;
    }
    bool session_answers_within(double seconds) {
        httplib::Client c("127.0.0.1", port);
        c.set_connection_timeout(1);
        c.set_read_timeout(static_cast<time_t>(seconds) + 1);
        auto t = Clock::now();
        auto r = c.Get("/api/session");
        return r && r->status == 200 && seconds_since(t) < seconds;
    }

    Registry registry = hostile_registry();
    fs::path workdir;
    std::unique_ptr<Server> server;
    std::thread thread;
    std::unique_ptr<httplib::Client> client;
    int port = 0;
};

std::string nested(size_t depth) {
    return R"({"params":{"a":)" + std::string(depth, '[') + std::string(depth, ']') + "}}";
}

}  // namespace

TEST_F(HostileTest, DeeplyNestedJsonIsRefusedBeforeParsing) {
    // 100 000 levels in 200 KB used to overflow the stack and kill the server with every job.
    auto deep = post_json("/api/echo", nested(100000));
    ASSERT_TRUE(deep);
    EXPECT_EQ(deep->status, 400);
    EXPECT_NE(Json::parse(deep->body)["error"].get<std::string>().find("nested deeper than"),
              std::string::npos)
        << deep->body;
    // 20 000 levels parsed, then wrote an 800 MB params.json (indentation grows with depth).
    auto medium = post_json("/api/echo", nested(20000));
    ASSERT_TRUE(medium);
    EXPECT_EQ(medium->status, 400);
    EXPECT_EQ(job_folders(), 0u);
    // Ordinary nesting still goes through, and the job's params.json stays as small as the body.
    std::string id = submit("echo", Json::parse(R"({"a":[[[[{"b":[1,2]}]]]]})"));
    ASSERT_FALSE(id.empty());
    EXPECT_EQ(wait_finished(id)["status"], "done");
    EXPECT_LT(fs::file_size(workdir / "jobs" / id / "params.json"), 100u);
    EXPECT_TRUE(session_answers_within(2));
}

TEST_F(HostileTest, OutOfRangeNumberIsA400WithAClearMessage) {
    for (const char* body : {R"({"params":{"volfrac":1e999}})", R"({"params":{"n":-1e400}})"}) {
        auto r = post_json("/api/echo", body);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << body << " → " << r->body;
        std::string error = Json::parse(r->body)["error"];
        EXPECT_NE(error.find("too large"), std::string::npos) << error;
        EXPECT_EQ(error.find("internal"), std::string::npos) << error;
        EXPECT_EQ(error.find("json.exception"), std::string::npos) << error;
    }
    httplib::MultipartFormDataItems items = {{"params", R"({"x":1e999})", "", ""}};
    auto form = client->Post("/api/echo", csrf(), items);
    ASSERT_TRUE(form);
    EXPECT_EQ(form->status, 400) << form->body;
}

TEST_F(HostileTest, ChunkedBodiesObeyTheBodyLimit) {
    // --max-body 1 (MB); 8 MB sent as chunks without a Content-Length.
    const std::string block(64 << 10, ' ');
    size_t sent = 0;
    auto r = client->Post(
        "/api/echo", csrf(),
        [&](size_t, httplib::DataSink& sink) {
            if (sent == 0) sink.write("{\"params\":{},\"pad\":\"", 20);
            if (sent < (8u << 20)) {
                sent += block.size();
                return sink.write(block.data(), block.size());
            }
            sink.write("\"}", 2);
            sink.done();
            return true;
        },
        "application/json");
    // Either the 413 arrives, or the server hangs up while the client is still sending.
    if (r) {
        EXPECT_EQ(r->status, 413) << r->body;
    }
    EXPECT_EQ(job_folders(), 0u);
    EXPECT_TRUE(session_answers_within(2));

    // A chunked multipart upload over the limit is refused the same way.
    RawSocket s(port);
    ASSERT_TRUE(s.ok());
    std::string head = "POST /api/echo HTTP/1.1\r\nHost: " + host() +
                       "\r\nX-CSRF-Token: " + server->csrf_token() +
                       "\r\nContent-Type: multipart/form-data; boundary=XX"
                       "\r\nTransfer-Encoding: chunked\r\n\r\n";
    std::string part =
        "--XX\r\nContent-Disposition: form-data; name=\"file\"; filename=\"a.stl\"\r\n\r\n";
    ASSERT_TRUE(s.send(head));
    auto chunk = [](const std::string& data) {
        char len[32];
        std::snprintf(len, sizeof len, "%zx\r\n", data.size());
        return len + data + "\r\n";
    };
    s.send(chunk(part));
    std::string reply;
    for (int k = 0; k < 64 && reply.empty(); ++k) {  // up to 4 MB, stopping at the answer
        if (!s.send(chunk(block))) break;
        reply = s.receive(0.01);
    }
    if (reply.empty()) reply = s.receive(2);
    if (!reply.empty()) {
        EXPECT_EQ(status_of(reply), 413) << reply.substr(0, 200);
    }
    EXPECT_EQ(job_folders(), 0u);
}

TEST_F(HostileTest, ASecondServerOnTheSamePortIsRefused) {
    ServerOptions o;
    o.port = port;
    o.jobs.workdir = workdir / "second";
    Server second(registry, o);
    EXPECT_THROW(second.bind(), std::runtime_error);
    EXPECT_TRUE(session_answers_within(2));
}

TEST_F(HostileTest, ACookiePlusAnyAuthorizationHeaderStillNeedsTheCsrfToken) {
    const std::string token = "correct-horse-battery";
    start([&](ServerOptions& o) { o.token = token; });
    httplib::Headers junk = {{"Cookie", "fabsynth_token=" + token},
                             {"Authorization", "Basic anVuazpqdW5r"}};
    auto r = client->Post("/api/echo", junk, R"({"params":{}})", "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << r->body;
    httplib::Headers wrong_bearer = {{"Cookie", "fabsynth_token=" + token},
                                     {"Authorization", "Bearer not-the-token"}};
    auto w = client->Post("/api/echo", wrong_bearer, R"({"params":{}})", "application/json");
    ASSERT_TRUE(w);
    EXPECT_EQ(w->status, 403) << w->body;
    EXPECT_EQ(job_folders(), 0u);
    // The real bearer token still stands in for the CSRF token (a page cannot send it).
    auto ok = client->Post("/api/echo", {{"Authorization", "Bearer " + token}}, R"({"params":{}})",
                           "application/json");
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 202);
}

TEST_F(HostileTest, APostWithoutContentLengthIsAnsweredAtOnce) {
    RawSocket s(port);
    ASSERT_TRUE(s.ok());
    auto t = Clock::now();
    ASSERT_TRUE(s.send("POST /api/echo HTTP/1.1\r\nHost: " + host() +
                       "\r\nX-CSRF-Token: " + server->csrf_token() +
                       "\r\nContent-Type: application/json\r\n\r\n{\"params\":{}}"));
    std::string reply = s.receive(3);
    EXPECT_LT(seconds_since(t), 2.0);
    EXPECT_EQ(status_of(reply), 411) << reply.substr(0, 200);
    EXPECT_EQ(job_folders(), 0u);
}

TEST_F(HostileTest, HalfOpenConnectionsDoNotStallTheSession) {
    std::vector<std::unique_ptr<RawSocket>> idle;
    for (int k = 0; k < 20; ++k) {
        idle.push_back(std::make_unique<RawSocket>(port));
        ASSERT_TRUE(idle.back()->ok());
        // Half a request line, or nothing at all: both used to hold a worker thread.
        if (k % 2) idle.back()->send("GET /api/sess");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(session_answers_within(1.5));
    std::string id = submit("echo", Json::object());
    EXPECT_EQ(wait_finished(id)["status"], "done");
}

TEST_F(HostileTest, EventStreamListenersAreCappedAndCancelStillWorks) {
    std::string id = submit("sleepy", Json::object());
    ASSERT_FALSE(id.empty());
    // 24 listeners that never read what they are sent.
    std::vector<std::unique_ptr<RawSocket>> listeners;
    for (int k = 0; k < 24; ++k) {
        listeners.push_back(std::make_unique<RawSocket>(port));
        listeners.back()->send("GET /api/jobs/" + id + "/events HTTP/1.1\r\nHost: " + host() +
                               "\r\n\r\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_TRUE(session_answers_within(1.5));
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(2);
    auto t = Clock::now();
    auto cancel = c.Post(("/api/jobs/" + id + "/cancel").c_str(), csrf(), "", "text/plain");
    ASSERT_TRUE(cancel);
    EXPECT_EQ(cancel->status, 200);
    EXPECT_LT(seconds_since(t), 1.5);
    EXPECT_EQ(wait_finished(id)["status"], "cancelled");
    int accepted = 0, refused = 0;
    for (auto& l : listeners) {
        int status = status_of(l->receive(2));
        accepted += status == 200;
        refused += status == 429;
    }
    EXPECT_GT(accepted, 0);
    EXPECT_GT(refused, 0);
    EXPECT_EQ(accepted + refused, 24);
}

TEST_F(HostileTest, JobsAreRetainedByCountAndBytes) {
    start([](ServerOptions& o) {
        o.jobs.keep_jobs = 100;
        o.jobs.keep_bytes = 1 << 20;
    });
    std::vector<std::string> ids;
    for (int k = 0; k < 5; ++k) {
        httplib::MultipartFormDataItems items = {
            {"params", "{}", "", ""},
            {"file", std::string(400 << 10, 'a' + char(k)), "big.stl", "model/stl"}};
        auto r = client->Post("/api/echo", csrf(), items);
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 202) << r->body;
        ids.push_back(Json::parse(r->body)["id"]);
        ASSERT_EQ(wait_finished(ids.back())["status"], "done");
    }
    // 5 × 400 KB inputs against 1 MB: the two newest stay, the oldest are gone with their files.
    EXPECT_LE(job_folders(), 2u);
    EXPECT_TRUE(fs::exists(workdir / "jobs" / ids.back()));
    EXPECT_FALSE(fs::exists(workdir / "jobs" / ids.front()));
    EXPECT_EQ(client->Get(("/api/jobs/" + ids.front()).c_str())->status, 404);
    EXPECT_EQ(client->Get(("/api/jobs/" + ids.back()).c_str())->status, 200);
}

TEST_F(HostileTest, OldJobFoldersArePrunedAtStart) {
    shutdown(true);
    // A previous run of the same --workdir left 6 job folders behind.
    for (int k = 0; k < 6; ++k) {
        fs::path d = workdir / "jobs" / (std::string(15, '0') + char('a' + k));
        fs::create_directories(d / "out");
        std::ofstream(d / "out" / "result.txt") << k;
        fs::last_write_time(d, fs::file_time_type::clock::now() - std::chrono::hours(6 - k));
    }
    start([](ServerOptions& o) { o.jobs.keep_jobs = 2; }, true);
    EXPECT_EQ(job_folders(), 2u);
    EXPECT_TRUE(fs::exists(workdir / "jobs" / (std::string(15, '0') + 'f')));
    // New jobs count with the old folders against the same limit.
    std::string id = submit("echo", Json::object());
    ASSERT_EQ(wait_finished(id)["status"], "done");
    EXPECT_EQ(job_folders(), 2u);
    EXPECT_TRUE(fs::exists(workdir / "jobs" / id));
}

TEST_F(HostileTest, AJobsFileListNeverFollowsSymlinks) {
    std::string id = submit("link", Json::object());
    Json j = wait_finished(id);
    ASSERT_EQ(j["status"], "done") << j.dump();
    std::vector<std::string> names;
    for (const Json& f : j["files"]) names.push_back(f["name"]);
    EXPECT_EQ(names, std::vector<std::string>{"real.txt"});
    for (const char* evil : {"/files/leak.txt", "/files/etc/passwd", "/files/etc/hostname"}) {
        auto r = client->Get(("/api/jobs/" + id + evil).c_str());
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 404) << evil;
        EXPECT_EQ(r->body.find("not for the client"), std::string::npos);
    }
}

TEST_F(HostileTest, OtherMethodsAndUnroutedPostsAreCappedToo) {
    auto put = client->Put("/api/echo", csrf(), std::string(1000, 'x'), "application/json");
    ASSERT_TRUE(put);
    EXPECT_EQ(put->status, 405);
    // An unrouted POST's chunked body is read through the same cap as a job's.
    const std::string block(64 << 10, 'x');
    size_t sent = 0;
    auto r = client->Post(
        "/nowhere", csrf(),
        [&](size_t, httplib::DataSink& sink) {
            if (sent >= (4u << 20)) {
                sink.done();
                return true;
            }
            sent += block.size();
            return sink.write(block.data(), block.size());
        },
        "text/plain");
    if (r) {
        EXPECT_EQ(r->status, 413) << r->body;
    }
    auto small = client->Post("/nowhere", csrf(), "x", "text/plain");
    ASSERT_TRUE(small);
    EXPECT_EQ(small->status, 404);
    EXPECT_TRUE(session_answers_within(2));
}
