// loom: the command line of the Loom fabric appearance pipeline.

#include <cstdlib>
#include <exception>

#include <loom/core/error.h>
#include <loom/core/error_line.h>
#include <loom/core/interrupt.h>

#include "command_line.h"

int main(int argc, char** argv) {
    CLI::App app{
        "Loom predicts how a woven fabric looks from the threads it is made of."};
    app.name("loom");
    loom::app::add_command_line(app);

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
