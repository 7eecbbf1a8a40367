// `fabsynth serve` end to end: the real binary on a free loopback port, real pipelines.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/json_io.h"
#include "server/security.h"

using fab::Json;
namespace fs = std::filesystem;

namespace {

class ServeProcess {
  public:
    explicit ServeProcess(const std::vector<std::string>& extra) {
        workdir = fs::temp_directory_path() / ("fab_serve_cli_" + fab::server::random_hex(4));
        int out[2];
        if (pipe(out) != 0) return;
        pid = fork();
        if (pid == 0) {
            dup2(out[1], 1);
            close(out[0]);
            std::vector<std::string> args = {FABSYNTH_BINARY, "serve",          "--port", "0",
                                             "--workdir",     workdir.string(), "--quiet"};
            args.insert(args.end(), extra.begin(), extra.end());
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            execv(argv[0], argv.data());
            _exit(127);
        }
        close(out[1]);
        std::string text;
        char buf[512];
        auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (port == 0 && std::chrono::steady_clock::now() < deadline) {
            ssize_t n = read(out[0], buf, sizeof buf);
            if (n <= 0) break;
            text.append(buf, size_t(n));
            size_t at = text.find("http://127.0.0.1:");
            if (at != std::string::npos && text.find('/', at + 17) != std::string::npos)
                port = std::stoi(text.substr(at + 17));
        }
        banner = text;
        stdout_fd = out[0];
    }
    ~ServeProcess() {
        if (pid > 0) {
            kill(pid, SIGTERM);
            int status = 0;
            waitpid(pid, &status, 0);
            exited_cleanly = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        }
        if (stdout_fd >= 0) close(stdout_fd);
        fs::remove_all(workdir);
    }
    pid_t pid = -1;
    int port = 0, stdout_fd = -1;
    bool exited_cleanly = false;
    std::string banner;
    fs::path workdir;
};

}  // namespace

TEST(ServeCommand, RunsTheTopoptExampleLikeTheCli) {
    ServeProcess serve({});
    ASSERT_GT(serve.port, 0) << serve.banner;
    httplib::Client c("127.0.0.1", serve.port);
    c.set_read_timeout(30);
    auto s = c.Get("/api/session");
    ASSERT_TRUE(s);
    Json session = Json::parse(s->body);
    bool has_topopt = false;
    for (const Json& p : session["available"]) has_topopt |= p["name"] == "topopt";
    if (!has_topopt) GTEST_SKIP() << "topopt is not in this build";
    auto index = c.Get("/");
    ASSERT_TRUE(index);
    EXPECT_EQ(index->status, 200);
    EXPECT_NE(index->body.find("app.js"), std::string::npos);

    Json example;
    for (const Json& p : session["available"])
        if (p["name"] == "topopt") example = p["example_params"];
    auto r = c.Post("/api/topopt", {{"X-CSRF-Token", session["csrf"].get<std::string>()}},
                    Json{{"params", example}}.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    std::string id = Json::parse(r->body)["id"];
    Json job;
    for (int i = 0; i < 600; ++i) {
        job = Json::parse(c.Get(("/api/jobs/" + id).c_str())->body);
        if (job["status"] != "queued" && job["status"] != "running") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_EQ(job["status"], "done") << job.dump();
    // top88's MBB 60x20, volfrac 0.5, penal 3, rmin 1.5: compliance 203.19 in 94 iterations.
    EXPECT_NEAR(job["figures"]["compliance"].get<double>(), 203.19, 0.01);
    std::vector<std::string> names;
    for (const Json& f : job["files"]) names.push_back(f["name"]);
    for (const char* want : {"density.png", "outline.dxf", "outline.svg", "result.json"})
        EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
    auto svg = c.Get(("/api/jobs/" + id + "/files/outline.svg").c_str());
    ASSERT_TRUE(svg);
    EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
    EXPECT_NE(svg->body.find("<svg"), std::string::npos);

    // A bad problem fails that job with the CLI's message; the server goes on.
    Json bad = example;
    bad["problem"]["volfrac"] = 2;
    auto rb = c.Post("/api/topopt", {{"X-CSRF-Token", session["csrf"].get<std::string>()}},
                     Json{{"params", bad}}.dump(), "application/json");
    ASSERT_TRUE(rb);
    std::string bad_id = Json::parse(rb->body)["id"];
    for (int i = 0; i < 100; ++i) {
        job = Json::parse(c.Get(("/api/jobs/" + bad_id).c_str())->body);
        if (job["status"] != "queued" && job["status"] != "running") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_EQ(job["status"], "failed");
    EXPECT_EQ(job["error_kind"], "input");
    EXPECT_EQ(job["error"], "problem.json: volume fraction must be in (0, 1], got 2");
    EXPECT_EQ(c.Get("/api/session")->status, 200);
}

TEST(ServeCommand, RefusesAnExposedBindWithoutToken) {
    std::string cmd = std::string(FABSYNTH_BINARY) + " serve --host 0.0.0.0 --port 0 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_TRUE(p);
    char buf[512] = {0};
    size_t n = fread(buf, 1, sizeof buf - 1, p);
    int status = pclose(p);
    std::string out(buf, n);
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_NE(out.find("--token"), std::string::npos) << out;
}

TEST(ServeCommand, ASecondServeOnAPortInUseExitsWithAClearError) {
    ServeProcess first({});
    ASSERT_GT(first.port, 0) << first.banner;
    fs::path workdir = fs::temp_directory_path() / ("fab_serve_cli_" + fab::server::random_hex(4));
    std::string cmd =
        std::string(FABSYNTH_BINARY) + " serve --quiet --port " + std::to_string(first.port) +
        " --workdir " + workdir.string() +
        " 2>&1 </dev/null & pid=$!; sleep 3; kill $pid 2>/dev/null && echo STILL-RUNNING; "
        "wait $pid; echo exit=$?";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_TRUE(p);
    std::string out;
    char buf[512];
    for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    pclose(p);
    fs::remove_all(workdir);
    EXPECT_EQ(out.find("STILL-RUNNING"), std::string::npos) << out;
    EXPECT_NE(out.find("exit=2"), std::string::npos) << out;
    EXPECT_NE(out.find("fabsynth: error: cannot listen on 127.0.0.1:" + std::to_string(first.port)),
              std::string::npos)
        << out;
    httplib::Client c("127.0.0.1", first.port);
    auto s = c.Get("/api/session");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->status, 200);
}
