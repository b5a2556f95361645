// loom: the command line of the Loom fabric appearance pipeline.

#include <cstdlib>
#include <exception>

#include <loom/core/error.h>
#include <loom/core/error_line.h>
#include <loom/core/interrupt.h>
#include <loom/core/log.h>
#include <loom/core/parallel.h>

#include "commands.h"

int main(int argc, char** argv) {
    CLI::App app{
        "Loom predicts how a woven fabric looks from the threads it is made of."};
    app.name("loom");
    app.require_subcommand(1);
    app.fallthrough();  // global options may also follow the subcommand
    int threads = 0;
    bool quiet = false, verbose = false;
    app.add_option("--threads", threads, "Worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("-q,--quiet", quiet, "Warnings and errors only; no progress bars");
    app.add_flag("-v,--verbose", verbose, "Debug messages");
    app.parse_complete_callback([&] {
        loom::init_logging(quiet     ? loom::Verbosity::Quiet
                           : verbose ? loom::Verbosity::Verbose
                                     : loom::Verbosity::Normal);
        loom::set_thread_count(threads);
    });
    loom::app::add_fit_command(app);
    loom::app::add_furnace_command(app);
    loom::app::add_invert_command(app);
    loom::app::add_merge_command(app);
    loom::app::add_predict_command(app);
    loom::app::add_render_command(app);
    loom::app::add_sim2d_command(app);
    loom::app::add_sim3d_command(app);
    loom::app::add_weave_command(app);

    // An exception that escapes where none may (a destructor, a noexcept function)
    // still ends in the one error line, not in the runtime's abort message.
    std::set_terminate([] {
        loom::print_error(loom::describe(std::current_exception()));
        std::_Exit(2);
    });
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        loom::print_error(loom::Error(e.what(), "command line").text());
        return 2;
    } catch (const loom::Interrupted&) {
        return 130;
    } catch (...) {
        // loom::Error for bad input; any other exception is described as what it is
        // (a file system failure, exhausted memory, or a bug in Loom), in the same line.
        loom::print_error(loom::describe(std::current_exception()));
        return 2;
    }
    return 0;
}
