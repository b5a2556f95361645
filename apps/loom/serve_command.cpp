// loom serve: the page that shows a cloth before it is woven (docs/serve.md).

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/serve/server.h>

#include "commands.h"

namespace loom::app {

namespace {

void run(const serve::ServeOptions& options) {
    InterruptGuard interrupt;
    serve::Server server(options);
    const int port = server.bind();
    // Always printed (also with -q): scripts and tests read the port from it.
    std::fprintf(stderr, "loom serve: http://%s:%d/ (Ctrl-C stops)\n",
                 options.host.c_str(), port);
    std::fflush(stderr);
    std::atomic<bool> done{false};
    std::thread watcher([&] {
        while (!done && !interrupt.interrupted())
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        server.stop();
    });
    server.listen();
    done = true;
    watcher.join();
    std::fprintf(stderr, "loom serve: stopped\n");
}

}  // namespace

void add_serve_command(CLI::App& app) {
    auto options = std::make_shared<serve::ServeOptions>();
    options->scenes = std::filesystem::path(LOOM_SOURCE_DIR) / "scenes";
    CLI::App* cmd = app.add_subcommand(
        "serve",
        "A page in the browser that shows the cloth of a draft and two threads, "
        "rendered as you change them");
    cmd->add_option("--port", options->port, "Port to listen on (0: any free one)")
        ->check(CLI::Range(0, 65535))
        ->capture_default_str();
    cmd->add_option(
           "--host", options->host,
           "Address to listen on (another than 127.0.0.1 lets other machines in)")
        ->capture_default_str();
    cmd->callback([options] { run(*options); });
}

}  // namespace loom::app
