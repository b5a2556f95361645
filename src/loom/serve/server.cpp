#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <loom/core/error.h>
#include <loom/core/error_line.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/formats/wif_file.h>
#include <loom/io/schemas/fiber_json.h>
#include <loom/serve/cloth_job.h>
#include <loom/serve/page_assets.h>
#include <loom/serve/server.h>
#include <loom/yarn/weave_draft.h>

// Last: it brings <resolv.h>, whose macro _res breaks Eigen's headers after it.
#include <httplib.h>

namespace loom::serve {

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t k_max_upload = 4 << 20;  ///< bytes
constexpr std::size_t k_max_sessions = 16, k_max_uploads = 64;
constexpr auto k_long_poll = 2s, k_first_image = 10s;

/// The built-in patterns the page offers (any yarn::builtin_draft spec is accepted).
const std::vector<std::string> k_patterns = {
    "plain", "basket:2", "twill:2/1", "twill:2/2", "twill:3/1", "satin:5", "satin:8"};

struct Session {
    std::mutex mutex;
    ClothSettings settings;
    json grid;  ///< the settings' draft's repeat, as the page draws it (grid_of)
    std::shared_ptr<const ClothJob> job;  ///< handlers hold it while they read it
    std::chrono::steady_clock::time_point used = std::chrono::steady_clock::now();
};

/// The repeat of \p draft (its first 64 x 64 threads) as the page draws it: ends, picks
/// and a '1' per cell where the warp is over, pick by pick.
json grid_of(const yarn::WeaveDraft& draft) {
    const yarn::WeaveDraft repeat = yarn::crop(draft, yarn::minimal_repeat(draft));
    const int ends = std::min(repeat.ends, 64), picks = std::min(repeat.picks, 64);
    std::string over;
    for (int p = 0; p < picks; ++p)
        for (int e = 0; e < ends; ++e) over += repeat.over(e, p) ? '1' : '0';
    return {{"ends", ends}, {"picks", picks}, {"warp_over", over}};
}

/// A thread (a preset or an upload) or a draft (an example or an upload), by id.
struct Thread {
    std::string name;
    inverse::FiberParams params;
};
struct Draft {
    std::string name;
    yarn::WeaveDraft draft;
};

void reply_json(httplib::Response& res, const json& body, int status = 200) {
    res.status = status;
    res.set_content(body.dump(), "application/json");
}

void reply_error(httplib::Response& res, const std::string& text, int status = 400) {
    reply_json(res, {{"error", printable(text)}}, status);
}

/// A client's file name made safe to show: printable, at most 80 bytes, no directories.
std::string display_name(const std::string& name, const std::string& fallback) {
    std::string base = fs::path(name).filename().string();
    if (base.empty()) base = fallback;
    base = printable(base);
    return base.size() > 80 ? base.substr(0, 80) : base;
}

}  // namespace

struct Server::State {
    ServeOptions options;
    httplib::Server http;
    fs::path scratch;  ///< this server's own folder for uploads being read

    std::mutex mutex;  ///< guards the maps below
    std::map<std::string, std::shared_ptr<Session>> sessions;
    std::map<std::string, Thread> threads;
    std::map<std::string, Draft> drafts;
    std::vector<std::string> upload_order;  ///< oldest first
    int uploads = 0;

    explicit State(const ServeOptions& o) : options(o) {
        scratch = fs::temp_directory_path() / fmt::format("loom-serve-{}", ::getpid());
        fs::create_directories(scratch);
        threads["sim3d"] = {"thread fitted to sim3d",
                            io::read_fiber_file(o.scenes / "thread_sim3d.json")};
        threads["capture"] = {"the synthetic capture's thread",
                              io::read_fiber_file(o.scenes / "capture" / "truth.json")};
        drafts["satin5_weft"] = {"satin5_weft.wif",
                                 io::read_wif_file(o.scenes / "satin5_weft.wif").draft};
        drafts["twill_2_2"] = {"twill_2_2.wif",
                               io::read_wif_file(o.scenes / "twill_2_2.wif").draft};
        sessions["default"] = std::make_shared<Session>();
        apply(*sessions["default"], json::object());
        routes();
    }

    ~State() {
        std::error_code ignored;
        fs::remove_all(scratch, ignored);
    }

    /// The draft of a pattern: a built-in spec, or "wif:ID".
    yarn::WeaveDraft draft_of(const std::string& pattern) {
        if (pattern.rfind("wif:", 0) == 0) {
            std::lock_guard lock(mutex);
            const auto it = drafts.find(pattern.substr(4));
            require(it != drafts.end(), fmt::format("no uploaded draft '{}'", pattern),
                    "settings");
            return it->second.draft;
        }
        return yarn::builtin_draft(pattern);
    }

    inverse::FiberParams thread_of(const std::string& id, const char* family) {
        std::lock_guard lock(mutex);
        const auto it = threads.find(id);
        require(it != threads.end(), fmt::format("no thread '{}' for the {}", id, family),
                "settings");
        return it->second.params;
    }

    /// \p session's settings updated by \p patch and its cloth restarted; Error (and the
    /// session unchanged) for a bad setting.
    void apply(Session& session, const json& patch) {
        std::shared_ptr<const ClothJob> old;
        {
            std::lock_guard lock(session.mutex);
            const ClothSettings s = updated(session.settings, patch);
            ClothInputs inputs{draft_of(s.pattern), thread_of(s.warp, "warp"),
                               thread_of(s.weft, "weft")};
            yarn::validate(yarn::resolved({s.ends_per_cm, s.picks_per_cm}, inputs.draft));
            session.settings = s;
            session.grid = grid_of(inputs.draft);
            old = std::move(session.job);
            session.job = std::make_shared<const ClothJob>(s, std::move(inputs));
        }
        // The old cloth stops and its thread ends here, or with the last reader.
        old.reset();
    }

    /// The session a request names (?session=ID; "default" if none); a new one when
    /// \p create, with the default settings and its cloth started before anyone sees
    /// it, replacing the least recently used beyond k_max_sessions.
    std::shared_ptr<Session> session_of(const httplib::Request& req, bool create) {
        const std::string id =
            req.has_param("session") ? req.get_param_value("session") : "default";
        static const std::regex valid("[A-Za-z0-9_-]{1,64}");
        require(std::regex_match(id, valid),
                "a session id is 1 to 64 letters, digits, '-' or '_'", "request");
        std::shared_ptr<Session> evicted, s, fresh;
        {
            std::lock_guard lock(mutex);
            const auto it = sessions.find(id);
            if (it != sessions.end()) {
                it->second->used = std::chrono::steady_clock::now();
                return it->second;
            }
            require(create, fmt::format("no session '{}'", id), "session");
        }
        fresh = std::make_shared<Session>();
        apply(*fresh, json::object());  // takes the lock itself
        {
            std::lock_guard lock(mutex);
            auto it = sessions.find(id);  // another request may have made it meanwhile
            if (it == sessions.end()) {
                if (sessions.size() >= k_max_sessions) {
                    auto oldest = sessions.end();
                    for (auto j = sessions.begin(); j != sessions.end(); ++j)
                        if (j->first != "default"
                            && (oldest == sessions.end()
                                || j->second->used < oldest->second->used))
                            oldest = j;
                    evicted = oldest->second;
                    sessions.erase(oldest);
                }
                it = sessions.emplace(id, std::move(fresh)).first;
            }
            it->second->used = std::chrono::steady_clock::now();
            s = it->second;
        }
        evicted.reset();  // its cloth stops outside the lock, and so does an unused
        fresh.reset();    // fresh one
        return s;
    }

    std::shared_ptr<const ClothJob> job_of(Session& s) {
        std::lock_guard lock(s.mutex);
        return s.job;
    }

    json status_json(Session& s, const ClothJob::Status& st) {
        json out;
        {
            std::lock_guard lock(s.mutex);
            out["settings"] = to_json(s.settings);
            out["draft"] = s.grid;
        }
        out["stage"] = st.stage;
        out["samples"] = st.samples;
        out["seconds"] = st.seconds;
        out["error"] = st.error.empty() ? json(nullptr) : json(st.error);
        out["patterns"] = k_patterns;
        std::lock_guard lock(mutex);
        for (const auto& [id, t] : threads)
            out["threads"].push_back({{"id", id}, {"name", t.name}});
        for (const auto& [id, d] : drafts)
            out["drafts"].push_back({{"id", "wif:" + id}, {"name", d.name}});
        return out;
    }

    /// Reads an upload (the request's body) with io's reader for its kind, from a file of
    /// this server's choosing; its errors name the upload, not the file.
    json upload(const httplib::Request& req) {
        const std::string kind = req.has_param("kind") ? req.get_param_value("kind") : "";
        require(kind == "wif" || kind == "thread",
                "an upload's kind is 'wif' or 'thread'", "upload");
        const std::string name = display_name(
            req.has_param("name") ? req.get_param_value("name") : "", "upload");
        int n = 0;
        {
            std::lock_guard lock(mutex);
            n = ++uploads;
        }
        const std::string id = fmt::format("upload-{}", n);
        const fs::path file = scratch / (id + (kind == "wif" ? ".wif" : ".json"));
        {
            std::ofstream out(file, std::ios::binary);
            out.write(req.body.data(), std::streamsize(req.body.size()));
            require(bool(out), "cannot store the upload", "upload");
        }
        json reply{
            {"id", kind == "wif" ? "wif:" + id : id}, {"name", name}, {"kind", kind}};
        try {
            if (kind == "wif") {
                io::WifDocument doc = io::read_wif_file(file);
                reply["warnings"] = doc.warnings.size();
                std::lock_guard lock(mutex);
                drafts[id] = {name, std::move(doc.draft)};
            } else {
                inverse::FiberParams params = io::read_fiber_file(file);
                std::lock_guard lock(mutex);
                threads[id] = {name, std::move(params)};
            }
        } catch (const Error& e) {
            std::error_code ignored;
            fs::remove(file, ignored);
            // Where: the upload's name in place of the scratch file's path.
            std::string where = e.where();
            const std::string path = file.string();
            if (where.rfind(path, 0) == 0) where = name + where.substr(path.size());
            throw Error(e.message(), where.empty() ? name : where);
        }
        std::error_code ignored;
        fs::remove(file, ignored);
        std::lock_guard lock(mutex);
        upload_order.push_back(id);
        if (upload_order.size() > k_max_uploads) {
            threads.erase(upload_order.front());
            drafts.erase(upload_order.front());
            upload_order.erase(upload_order.begin());
        }
        return reply;
    }

    void image_reply(httplib::Response& res, const std::optional<render::Image>& image,
                     const ClothJob::Status& status, const std::string& name,
                     const char* type) {
        if (!image && status.stage == "failed")
            return reply_error(res, "the cloth failed: " + status.error, 400);
        if (!image)
            return reply_error(res, "no image yet: the cloth is being woven", 503);
        res.set_header("Cache-Control", "no-store");
        res.set_content(io::encode_image(*image, name), type);
    }

    void routes() {
        for (const PageFile& f : page_files())
            http.Get(std::string(f.path),
                     [f](const httplib::Request&, httplib::Response& res) {
                         res.set_content(std::string(f.body), std::string(f.type));
                     });
        http.Get("/status", [this](const httplib::Request& req, httplib::Response& res) {
            const auto s = session_of(req, false);
            const auto job = job_of(*s);
            ClothJob::Status st = job->status();
            if (req.has_param("after")) {
                const int after = std::stoi(req.get_param_value("after"));
                st = job->wait_for(after, k_long_poll);
            }
            reply_json(res, status_json(*s, st));
        });
        http.Post("/settings",
                  [this](const httplib::Request& req, httplib::Response& res) {
                      json patch;
                      try {
                          patch = json::parse(req.body);
                      } catch (const json::parse_error&) {
                          throw Error("the settings are not JSON", "settings");
                      }
                      const auto s = session_of(req, true);
                      apply(*s, patch);
                      reply_json(res, status_json(*s, job_of(*s)->status()));
                  });
        http.Post("/upload", [this](const httplib::Request& req, httplib::Response& res) {
            reply_json(res, upload(req));
        });
        const auto image_route = [this](const char* name, const char* type, bool top) {
            return [this, name, type, top](const httplib::Request& req,
                                           httplib::Response& res) {
                const auto s = session_of(req, false);
                const auto job = job_of(*s);
                const ClothJob::Status status =
                    top ? job->status() : job->wait_for(0, k_first_image);
                image_reply(res, top ? job->top() : job->image(), status, name, type);
            };
        };
        http.Get("/preview.png", image_route("preview.png", "image/png", false));
        http.Get("/preview.exr", image_route("preview.exr", "image/x-exr", false));
        http.Get("/patch.png", image_route("patch.png", "image/png", true));

        http.set_exception_handler([](const httplib::Request&, httplib::Response& res,
                                      std::exception_ptr e) {
            try {
                std::rethrow_exception(e);
            } catch (const Error& error) {
                reply_error(res, error.text(), error.where() == "session" ? 404 : 400);
            } catch (const std::invalid_argument&) {
                reply_error(res, "a number parameter is not a number", 400);
            } catch (const std::out_of_range&) {
                reply_error(res, "a number parameter is out of range", 400);
            } catch (...) {
                reply_error(res, describe(std::current_exception()), 500);
            }
        });
        http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
            if (!res.body.empty()) return;
            if (res.status == 413)
                reply_error(
                    res,
                    fmt::format("the request is larger than {} MB", k_max_upload >> 20),
                    413);
            else if (res.status == 404)
                reply_error(res, "no such page", 404);
        });
        http.set_payload_max_length(k_max_upload);
        http.set_read_timeout(5, 0);
        http.set_write_timeout(5, 0);
        http.set_keep_alive_timeout(5);
        http.new_task_queue = [] { return new httplib::ThreadPool(24); };
    }
};

Server::Server(const ServeOptions& options) : m(std::make_unique<State>(options)) {}

Server::~Server() = default;

int Server::bind() {
    const std::string where = fmt::format("{}:{}", m->options.host, m->options.port);
    int port = m->options.port;
    if (port == 0) {
        port = m->http.bind_to_any_port(m->options.host);
        require(port > 0, "cannot listen on any port", m->options.host);
    } else {
        require(m->http.bind_to_port(m->options.host, port),
                "cannot listen there (in use, or not this machine's address?)", where);
    }
    return port;
}

void Server::listen() {
    m->http.listen_after_bind();
}

void Server::stop() {
    m->http.stop();
}

}  // namespace loom::serve
