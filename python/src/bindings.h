#pragma once

#include <stdexcept>

#include <pybind11/pybind11.h>

namespace loom::python {

/// A failure the command line would report in its error line (`loom.Error`, a
/// ValueError): the line's text after "loom: error: ".
struct CommandError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Registers loom.Error.
void bind_errors(pybind11::module_& m);

/// run(args, progress) and read_image(path) (command_bindings.cpp).
void bind_commands(pybind11::module_& m);

/// The fiber models, vectorised over numpy arrays (bcsdf_bindings.cpp).
void bind_bcsdfs(pybind11::module_& m);

/// Rethrows the exception \p e as the Python exception the package raises for it:
/// loom.Error with the CLI's error text (a command-line parse error named so), or
/// KeyboardInterrupt for loom::Interrupted.
[[noreturn]] void raise_as_python(const std::exception_ptr& e);

}  // namespace loom::python
