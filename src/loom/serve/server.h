#pragma once

#include <filesystem>
#include <memory>
#include <string>

namespace loom::serve {

struct ServeOptions {
    std::string host = "127.0.0.1";
    int port = 8080;  ///< 0: any free port
    /// Where the thread presets and example drafts are (the repository's scenes/).
    std::filesystem::path scenes;
};

/// \brief The HTTP server of `loom serve` (docs/serve.md): the page, and per browser tab
/// (a session named by the page) its cloth's settings, its progressive render, the draft
/// and the woven patch; uploads of WIF drafts and loom.thread/1 files, parsed by io's
/// readers. Requests are bounded in size (uploads 4 MB) and time; a bad request gets a
/// one-line error and the server goes on. The session "default" renders the default
/// cloth from the start.
class Server {
public:
    explicit Server(const ServeOptions& options);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    /// Binds the listening socket; returns the port (options.port, or the one chosen).
    /// Throws Error if it cannot.
    int bind();
    /// Serves until stop() (from another thread).
    void listen();
    void stop();

private:
    struct State;
    std::unique_ptr<State> m;
};

}  // namespace loom::serve
