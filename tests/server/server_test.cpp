// The HTTP server end to end on an ephemeral loopback port, with fake pipelines.
#include "server/server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "server/security.h"

using namespace fab::server;
using fab::Json;
namespace fs = std::filesystem;

namespace {

Registry fake_registry() {
    Registry r;
    r.add({"fake",
           "Fake",
           [](JobContext& c) {
               std::string text = c.params.value("text", "");
               if (text == "bad") throw fab::InputError("params", "text must not be 'bad'");
               c.progress(0.5, "half way");
               std::ofstream(c.output("echo.txt")) << text;
               fs::create_directories(c.output_dir / "sub");
               std::ofstream(c.output("sub/inputs.txt")) << c.inputs.size();
               for (const std::string& name : c.inputs) {
                   std::ifstream in(c.input(name), std::ios::binary);
                   std::ofstream(c.output("copy_" + name), std::ios::binary) << in.rdbuf();
               }
               return Json{{"length", text.size()}, {"inputs", c.inputs}};
           },
           Json{{"text", "hello"}},
           {}});
    r.add({"boom",
           "Boom",
           [](JobContext&) -> Json { throw std::runtime_error("the pipeline exploded"); },
           {},
           {}});
    r.add({"crash", "Crash", [](JobContext&) -> Json { std::abort(); }, {}, {}});
    r.add({"sleepy",
           "Sleepy",
           [](JobContext&) -> Json {
               std::this_thread::sleep_for(std::chrono::seconds(30));
               return {};
           },
           {},
           {}});
    return r;
}

class ServerTest : public ::testing::Test {
  protected:
    void SetUp() override { start({}); }
    void TearDown() override { shutdown(); }

    void start(const std::string& token, const std::string& host = "127.0.0.1") {
        shutdown();
        workdir = fs::temp_directory_path() / ("fab_server_" + random_hex(4));
        ServerOptions o;
        o.host = host;
        o.port = 0;
        o.token = token;
        o.max_body_mb = 1;
        o.jobs.workdir = workdir;
        o.jobs.workers = 2;
        o.jobs.limits.seconds = 5;
        server = std::make_unique<Server>(registry, o);
        port = server->bind();
        thread = std::thread([this] { server->run(); });
        client = std::make_unique<httplib::Client>("127.0.0.1", port);
        client->set_read_timeout(10);
    }
    void shutdown() {
        if (!server) return;
        server->stop();
        thread.join();
        server.reset();
        fs::remove_all(workdir);
    }

    httplib::Headers csrf() const { return {{"X-CSRF-Token", server->csrf_token()}}; }

    std::string submit(const std::string& pipeline, const Json& params) {
        auto r = client->Post(("/api/" + pipeline).c_str(), csrf(), Json{{"params", params}}.dump(),
                              "application/json");
        EXPECT_TRUE(r);
        if (!r) return "";
        EXPECT_EQ(r->status, 202) << r->body;
        return Json::parse(r->body).value("id", "");
    }

    Json wait_finished(const std::string& id) {
        for (int i = 0; i < 200; ++i) {
            auto r = client->Get(("/api/jobs/" + id).c_str());
            if (!r || r->status != 200) return Json();
            Json j = Json::parse(r->body);
            if (j["status"] != "queued" && j["status"] != "running") return j;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        return Json();
    }

    Registry registry = fake_registry();
    fs::path workdir;
    std::unique_ptr<Server> server;
    std::thread thread;
    std::unique_ptr<httplib::Client> client;
    int port = 0;
};

}  // namespace

TEST_F(ServerTest, SessionListsPipelinesAndTheCsrfToken) {
    auto r = client->Get("/api/session");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    Json j = Json::parse(r->body);
    EXPECT_EQ(j["csrf"], server->csrf_token());
    EXPECT_EQ(j["available"].size(), 4u);
    EXPECT_EQ(j["available"][2]["name"], "fake");
    EXPECT_EQ(j["available"][2]["example_params"]["text"], "hello");
    EXPECT_EQ(j["known"].size(), 5u);
    EXPECT_EQ(j["missing"]["slice"], "'slice' is not in this build");
    EXPECT_EQ(r->get_header_value("X-Frame-Options"), "DENY");
}

TEST_F(ServerTest, JobLifecycleFromQueueToDownloads) {
    std::string id = submit("fake", {{"text", "plank"}});
    ASSERT_EQ(id.size(), 16u);
    Json j = wait_finished(id);
    ASSERT_EQ(j["status"], "done") << j.dump();
    EXPECT_EQ(j["progress"], 1.0);
    EXPECT_EQ(j["figures"]["length"], 5);
    ASSERT_EQ(j["files"].size(), 2u);
    EXPECT_EQ(j["files"][0]["name"], "echo.txt");
    EXPECT_EQ(j["files"][1]["name"], "sub/inputs.txt");
    auto f = client->Get(j["files"][0]["url"].get<std::string>().c_str());
    ASSERT_TRUE(f);
    EXPECT_EQ(f->status, 200);
    EXPECT_EQ(f->body, "plank");
    auto sub = client->Get(("/api/jobs/" + id + "/files/sub/inputs.txt?download=1").c_str());
    ASSERT_TRUE(sub);
    EXPECT_EQ(sub->body, "0");
    EXPECT_EQ(sub->get_header_value("Content-Disposition"), "attachment; filename=\"inputs.txt\"");
    auto list = client->Get("/api/jobs");
    EXPECT_EQ(Json::parse(list->body)["jobs"][0]["id"], id);
}

TEST_F(ServerTest, DownloadsCannotLeaveTheJobDirectory) {
    std::string id = submit("fake", {{"text", "x"}});
    ASSERT_EQ(wait_finished(id)["status"], "done");
    std::ofstream(workdir / "jobs" / id / "params_copy.txt") << "outside out/";
    for (const char* evil :
         {"/files/../params.json", "/files/..%2Fparams.json", "/files/%2E%2E/params.json",
          "/files/sub/..%2F..%2Fparams.json", "/files/..%5Cparams.json"}) {
        auto r = client->Get(("/api/jobs/" + id + evil).c_str());
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 404) << evil << " → " << r->body;
        EXPECT_EQ(r->body.find("\"text\""), std::string::npos) << evil;
    }
    auto r = client->Get("/api/jobs/../../etc/passwd");
    ASSERT_TRUE(r);
    EXPECT_NE(r->status, 200);
}

TEST_F(ServerTest, UploadsAreSanitisedAndKeptInTheJob) {
    httplib::MultipartFormDataItems items = {
        {"params", R"({"text":"up"})", "", ""},
        {"file", "solid a\nendsolid a\n", "../../../evil.stl", "model/stl"},
        {"file", "second", "evil.stl", "model/stl"},
    };
    auto r = client->Post("/api/fake", csrf(), items);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    std::string id = Json::parse(r->body)["id"];
    Json j = wait_finished(id);
    ASSERT_EQ(j["status"], "done") << j.dump();
    EXPECT_EQ(j["inputs"], (Json{"evil.stl", "evil-1.stl"}));
    EXPECT_TRUE(fs::exists(workdir / "jobs" / id / "in" / "evil.stl"));
    EXPECT_FALSE(fs::exists(workdir / "evil.stl"));
    EXPECT_FALSE(fs::exists(workdir.parent_path() / "evil.stl"));
    auto copy = client->Get(("/api/jobs/" + id + "/files/copy_evil-1.stl").c_str());
    EXPECT_EQ(copy->body, "second");
}

TEST_F(ServerTest, MalformedRequestsGet400WithAMessage) {
    auto bad_json = client->Post("/api/fake", csrf(), "{\"params\": {", "application/json");
    ASSERT_TRUE(bad_json);
    EXPECT_EQ(bad_json->status, 400);
    EXPECT_EQ(Json::parse(bad_json->body)["error"],
              "the request body is not valid JSON (error at byte 13)");
    auto not_object = client->Post("/api/fake", csrf(), R"({"params": [1,2]})", "application/json");
    EXPECT_EQ(not_object->status, 400);
    EXPECT_EQ(Json::parse(not_object->body)["error"], "'params' must be a JSON object");
    auto bad_flag = client->Post("/api/fake", csrf(), R"({"example": "yes"})", "application/json");
    EXPECT_EQ(bad_flag->status, 400);
    auto wrong_type = client->Post("/api/fake", csrf(), "text=1", "text/plain");
    EXPECT_EQ(wrong_type->status, 415);
    auto bad_name =
        client->Post("/api/fake", csrf(), httplib::MultipartFormDataItems{{"f", "x", "..", ""}});
    EXPECT_EQ(bad_name->status, 400);
    EXPECT_EQ(Json::parse(bad_name->body)["error"], "bad upload file name '..'");
    auto no_job = client->Get("/api/jobs/0123456789abcdef");
    EXPECT_EQ(no_job->status, 404);
    auto not_built = client->Post("/api/slice", csrf(), "{}", "application/json");
    EXPECT_EQ(not_built->status, 404);
    EXPECT_EQ(Json::parse(not_built->body)["error"], "'slice' is not in this build");
}

TEST_F(ServerTest, OversizedBodiesAreRefused) {
    std::string big(2 << 20, 'x');
    auto r = client->Post("/api/fake", csrf(), big, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 413);
}

TEST_F(ServerTest, FailingAndCrashingJobsLeaveTheServerAnswering) {
    std::string boom = submit("boom", Json::object());
    std::string crash = submit("crash", Json::object());
    std::string input = submit("fake", {{"text", "bad"}});
    Json b = wait_finished(boom), c = wait_finished(crash), i = wait_finished(input);
    EXPECT_EQ(b["status"], "failed");
    EXPECT_EQ(b["error"], "internal error: the pipeline exploded");
    EXPECT_EQ(c["status"], "failed");
    EXPECT_EQ(c["error_kind"], "crash");
    EXPECT_EQ(i["error_kind"], "input");
    EXPECT_EQ(i["error"], "params: text must not be 'bad'");
    std::string ok = submit("fake", {{"text", "still here"}});
    EXPECT_EQ(wait_finished(ok)["status"], "done");
    auto s = client->Get("/api/session");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->status, 200);
}

TEST_F(ServerTest, ConcurrentJobsRunInTheirOwnDirectories) {
    std::vector<std::string> ids;
    for (int k = 0; k < 4; ++k)
        ids.push_back(submit("fake", {{"text", "job" + std::to_string(k)}}));
    for (int k = 0; k < 4; ++k) {
        Json j = wait_finished(ids[k]);
        ASSERT_EQ(j["status"], "done");
        auto f = client->Get(("/api/jobs/" + ids[k] + "/files/echo.txt").c_str());
        EXPECT_EQ(f->body, "job" + std::to_string(k));
    }
    EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 4u);
}

TEST_F(ServerTest, CancelAndTimeLimit) {
    std::string id = submit("sleepy", Json::object());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    auto r = client->Post(("/api/jobs/" + id + "/cancel").c_str(), csrf(), "", "text/plain");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(wait_finished(id)["status"], "cancelled");
}

TEST_F(ServerTest, EventsStreamEndsWithTheFinalState) {
    std::string id = submit("fake", {{"text", "sse"}});
    auto r = client->Get(("/api/jobs/" + id + "/events").c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
    size_t last = r->body.rfind("data: ");
    ASSERT_NE(last, std::string::npos);
    Json j = Json::parse(r->body.substr(last + 6));
    EXPECT_EQ(j["status"], "done");
    EXPECT_FALSE(j.contains("params"));  // every event would carry them again
}

TEST_F(ServerTest, StateChangingRequestsNeedTheCsrfToken) {
    auto none = client->Post("/api/fake", "{}", "application/json");
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 403);
    auto wrong = client->Post("/api/fake", {{"X-CSRF-Token", "0000"}}, "{}", "application/json");
    EXPECT_EQ(wrong->status, 403);
}

TEST_F(ServerTest, ForeignHostAndOriginAreRefused) {
    auto rebinding =
        client->Get("/api/session", {{"Host", "evil.example:" + std::to_string(port)}});
    ASSERT_TRUE(rebinding);
    EXPECT_EQ(rebinding->status, 403);
    auto cross = client->Post(
        "/api/fake", {{"Origin", "http://evil.example"}, {"X-CSRF-Token", server->csrf_token()}},
        "{}", "application/json");
    EXPECT_EQ(cross->status, 403);
    auto same = client->Post("/api/fake",
                             {{"Origin", "http://localhost:" + std::to_string(port)},
                              {"X-CSRF-Token", server->csrf_token()}},
                             "{}", "application/json");
    EXPECT_EQ(same->status, 202);
}

TEST_F(ServerTest, TokenIsRequiredEverywhereWhenSet) {
    start("correct-horse-battery");
    auto none = client->Get("/api/session");
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 401);
    auto wrong = client->Get("/api/session", {{"Authorization", "Bearer correct-horse-batterz"}});
    EXPECT_EQ(wrong->status, 401);
    auto right = client->Get("/api/session", {{"Authorization", "Bearer correct-horse-battery"}});
    EXPECT_EQ(right->status, 200);
    auto cookie =
        client->Get("/api/session", {{"Cookie", "a=b; fabsynth_token=correct-horse-battery"}});
    EXPECT_EQ(cookie->status, 200);
    auto login = client->Get("/?token=correct-horse-battery");
    EXPECT_EQ(login->status, 303);
    EXPECT_EQ(login->get_header_value("Set-Cookie"),
              "fabsynth_token=correct-horse-battery; Path=/; HttpOnly; SameSite=Strict");
    // A bearer token stands in for the CSRF token (a page cannot set it cross-site).
    auto post = client->Post("/api/fake", {{"Authorization", "Bearer correct-horse-battery"}},
                             R"({"params":{"text":"t"}})", "application/json");
    EXPECT_EQ(post->status, 202);
}

TEST(ServerOptionsTest, NonLoopbackBindNeedsAToken) {
    ServerOptions o;
    o.host = "0.0.0.0";
    EXPECT_THROW(validate(o), fab::InputError);
    o.token = "short";
    EXPECT_THROW(validate(o), fab::InputError);
    o.token = "long-enough-token";
    EXPECT_NO_THROW(validate(o));
    ServerOptions local;
    EXPECT_NO_THROW(validate(local));
}
