#include "command_line.h"

#include <memory>

#include <loom/core/log.h>
#include <loom/core/parallel.h>

#include "commands.h"

namespace loom::app {

void add_command_line(CLI::App& app) {
    app.require_subcommand(1);
    app.fallthrough();  // global options may also follow the subcommand
    struct Globals {
        int threads = 0;
        bool quiet = false, verbose = false;
    };
    auto g = std::make_shared<Globals>();
    app.add_option("--threads", g->threads, "Worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("-q,--quiet", g->quiet, "Warnings and errors only; no progress bars");
    app.add_flag("-v,--verbose", g->verbose, "Debug messages");
    app.parse_complete_callback([g] {
        init_logging(g->quiet     ? Verbosity::Quiet
                     : g->verbose ? Verbosity::Verbose
                                  : Verbosity::Normal);
        set_thread_count(g->threads);
    });
    add_fit_command(app);
    add_furnace_command(app);
    add_invert_command(app);
    add_merge_command(app);
    add_predict_command(app);
    add_render_command(app);
    add_serve_command(app);
    add_sim2d_command(app);
    add_sim3d_command(app);
    add_weave_command(app);
}

}  // namespace loom::app
