// The command line run in-process: loom._loom.run(args, progress) parses and runs exactly
// what `loom ARGS...` would (apps/loom/command_line.h), with the GIL released, progress
// reported to a Python callable and Ctrl-C turned into KeyboardInterrupt after the
// command has written what it finished.

#include <algorithm>
#include <exception>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <loom/core/error.h>
#include <loom/core/error_line.h>
#include <loom/core/interrupt.h>
#include <loom/core/progress.h>
#include <loom/io/formats/image_file.h>

#include "bindings.h"
#include "command_line.h"

namespace py = pybind11;

namespace loom::python {

namespace {

/// Removes the progress observer when a run ends, however it ends.
struct ObserverScope {
    ~ObserverScope() { set_progress_observer({}); }
};

/// Runs `loom ARGS...`; returns what the command printed for --help, else "". One run
/// at a time: the library's thread count, log level and Ctrl-C flag are per process.
std::string run(const std::vector<std::string>& args, const py::object& progress) {
    static std::mutex one_at_a_time;
    std::unique_lock lock(one_at_a_time, std::defer_lock);
    {
        py::gil_scoped_release release;
        lock.lock();
    }
    // A callback that raises stops the run as Ctrl-C would; its exception is re-raised.
    std::exception_ptr callback_error;
    ObserverScope scope;
    if (!progress.is_none())
        set_progress_observer(
            [&](const std::string& label, std::uint64_t done, std::uint64_t total) {
                py::gil_scoped_acquire gil;
                if (callback_error) return;
                try {
                    progress(label, done, total);
                } catch (py::error_already_set&) {
                    callback_error = std::current_exception();
                    request_interrupt();
                }
            });
    std::exception_ptr error;
    std::string help;
    {
        py::gil_scoped_release release;
        CLI::App app{
            "Loom predicts how a woven fabric looks from the threads it is made of."};
        app.name("loom");
        try {
            app::add_command_line(app);
            std::vector<std::string> reversed(args.rbegin(), args.rend());
            app.parse(reversed);
        } catch (const CLI::Success& e) {
            std::ostringstream out, err;
            app.exit(e, out, err);
            help = out.str();
        } catch (...) {
            error = std::current_exception();
        }
    }
    if (callback_error) std::rethrow_exception(callback_error);
    if (error) raise_as_python(error);
    return help;
}

/// A linear RGB image as a float32 array (height, width, 3), top row first.
py::array_t<float> read_image(const std::string& path) {
    render::Image image;
    try {
        image = io::read_image(path);
    } catch (...) {
        raise_as_python(std::current_exception());
    }
    py::array_t<float> out({image.height, image.width, 3});
    float* data = out.mutable_data();
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) data[3 * i + std::size_t(c)] = image.pixels[i][c];
    return out;
}

}  // namespace

void raise_as_python(const std::exception_ptr& e) {
    try {
        std::rethrow_exception(e);
    } catch (const Interrupted&) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
    } catch (const CLI::ParseError& p) {
        throw CommandError(Error(p.what(), "command line").text());
    } catch (const py::error_already_set&) {
        throw;
    } catch (...) {
        throw CommandError(printable(describe(std::current_exception())));
    }
}

void bind_errors(py::module_& m) {
    py::register_exception<CommandError>(m, "Error", PyExc_ValueError);
}

void bind_commands(py::module_& m) {
    m.def("run", &run, py::arg("args"), py::arg("progress") = py::none(),
          "Runs `loom ARGS...` in this process (the GIL released); returns the text "
          "--help prints, else ''. progress(label, done, total) is called about ten "
          "times a second from the run's threads. Raises loom.Error with the error "
          "line's text, KeyboardInterrupt after a Ctrl-C (the command has written what "
          "it finished).");
    m.def(
        "read_image", &read_image, py::arg("path"),
        "An EXR, PFM or PNG/JPEG image as linear float32 RGB, shape (height, width, 3).");
}

}  // namespace loom::python
