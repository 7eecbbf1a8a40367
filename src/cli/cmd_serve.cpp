// fabsynth serve — the local web app (src/server) over every pipeline in this build.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/parse_args.h"
#include "core/error.h"
#include "server/security.h"
#include "server/server.h"

namespace fab::cli {

namespace {

fab::server::Server* g_server = nullptr;  // for the signal handler only
void on_signal(int) {
    if (g_server) g_server->stop();
}

// `fabsynth ARGS…` inside a job's child process: the same code path as the command line.
int run_command(const std::vector<std::string>& args) {
    static const std::vector<std::pair<std::string, int (*)(const Args&)>> commands = {
        {"slice", run_slice},         {"supports", run_supports},     {"topopt", run_topopt},
        {"mechanism", run_mechanism}, {"furniture", run_furniture},   {"nest", run_nest},
        {"shelf", run_shelf},         {"shelf-edit", run_shelf_edit}, {"info", run_info}};
    if (args.empty()) throw InputError("", "no command");
    for (const auto& [name, fn] : commands)
        if (name == args[0]) return fn(apply_common_options(Args(args.begin() + 1, args.end())));
    throw InputError("", "unknown command '" + args[0] + "'");
}

std::filesystem::path make_workdir(const std::string& given) {
    if (!given.empty()) return given;
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path dir = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                ("fabsynth-serve-" + fab::server::random_hex(4));
    return dir;
}

}  // namespace

int run_serve(const Args& args) {
    CLI::App app{"fabsynth serve: the local web app and JSON API for every pipeline"};
    fab::server::ServerOptions o;
    std::string workdir, web, examples;
    double job_seconds = 600;
    size_t job_memory = 4096;
    size_t keep_mb = o.jobs.keep_bytes >> 20;
    app.add_option("--host", o.host, "address to listen on (loopback by default)")
        ->capture_default_str();
    app.add_option("--port", o.port, "TCP port (0: any free port)")->capture_default_str();
    app.add_option("--workdir", workdir,
                   "where jobs keep inputs and outputs (default: a new dir in $TMPDIR)");
    app.add_option("--token", o.token, "secret every request must carry; required off loopback");
    app.add_option("--max-body", o.max_body_mb, "largest request body in MB")
        ->capture_default_str();
    app.add_option("--jobs", o.jobs.workers, "jobs running at once")->capture_default_str();
    app.add_option("--job-seconds", job_seconds, "wall-clock limit of one job")
        ->capture_default_str();
    app.add_option("--job-memory", job_memory, "address-space limit of one job in MB (0: none)")
        ->capture_default_str();
    app.add_option("--keep-jobs", o.jobs.keep_jobs,
                   "job folders kept in the work dir (the oldest finished ones are removed)")
        ->capture_default_str();
    app.add_option("--keep-mb", keep_mb, "MB of job folders kept in the work dir")
        ->capture_default_str();
    app.add_option("--web", web, "folder of the web app (default: the source tree's web/)");
    app.add_option("--examples", examples, "folder of the bundled examples");
    app.add_flag("--log", o.log_requests, "print one line per request on stderr");
    if (!parse_args(app, args, "serve")) return 0;
    o.web_dir = web.empty() ? fab::server::default_web_dir() : std::filesystem::path(web);
    o.jobs.workdir = make_workdir(workdir);
    o.jobs.examples_dir =
        examples.empty() ? fab::server::default_examples_dir() : std::filesystem::path(examples);
    o.jobs.limits.seconds = job_seconds;
    o.jobs.limits.memory_mb = job_memory;
    o.jobs.keep_bytes = uintmax_t(keep_mb) << 20;
    o.jobs.run_command = run_command;
    fab::server::validate(o);
    if (!std::filesystem::is_directory(o.web_dir)) {
        std::fprintf(stderr, "fabsynth serve: no web app at %s (API only)\n",
                     o.web_dir.string().c_str());
        o.web_dir.clear();
    }

    fab::server::Registry registry;
    fab::server::register_builtin_pipelines(registry);
    fab::server::Server server(registry, o);
    int port = 0;
    try {
        port = server.bind();
    } catch (const std::runtime_error& e) {
        throw InputError("", e.what());
    }
    std::string shown_host =
        fab::server::is_wildcard_address(o.host) ? "<this machine's address>" : o.host;
    if (shown_host.find(':') != std::string::npos) shown_host = "[" + shown_host + "]";
    std::printf("fabsynth serve: http://%s:%d/%s  (work dir %s; pipelines:", shown_host.c_str(),
                port, o.token.empty() ? "" : "?token=…", o.jobs.workdir.string().c_str());
    for (const auto& [name, p] : registry.all()) std::printf(" %s", name.c_str());
    std::printf(")\n");
    std::fflush(stdout);
    g_server = &server;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    server.run();
    g_server = nullptr;
    return 0;
}

}  // namespace fab::cli
