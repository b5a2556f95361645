// The `loom._loom` extension: the command line run in-process (what the loom package's
// functions call), images read into numpy, and the fiber models (bcsdf_bindings.cpp).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"

PYBIND11_MODULE(_loom, m) {
    m.doc() = "The compiled half of the loom package (use `import loom`).";
    loom::python::bind_errors(m);
    loom::python::bind_commands(m);
    loom::python::bind_bcsdfs(m);
}
