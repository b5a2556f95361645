// The fiber models (fiber/bcsdf.h) for numpy: built from a loom.thread/1 document (the
// same validated reader as the files), evaluated, sampled and their densities taken over
// arrays of offsets h and directions in the fiber frame of docs/conventions.md. The
// package's classes (loom.ChiangBcsdf, loom.ThreadBcsdf) broadcast the arrays and call
// the flat methods here.

#include <cmath>
#include <string>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>

#include <loom/core/error.h>
#include <loom/fiber/bcsdf.h>
#include <loom/inverse/invert.h>
#include <loom/io/schemas/fiber_json.h>

#include "bindings.h"

namespace py = pybind11;

namespace loom::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The length of the flat array \p a of \p width values per item, checked.
std::size_t items(const Array& a, py::ssize_t width, const char* name) {
    const bool flat = width == 1 ? a.ndim() == 1 : a.ndim() == 2 && a.shape(1) == width;
    if (!flat)
        throw CommandError(fmt::format("{} must have shape (n{}), got {} dimensions",
                                       name, width == 1 ? "" : fmt::format(", {}", width),
                                       a.ndim()));
    return std::size_t(a.shape(0));
}

void require_same(std::size_t n, std::size_t m, const char* name) {
    if (n != m)
        throw CommandError(
            fmt::format("{} holds {} items where the offsets h hold {}", name, m, n));
}

/// The unit direction \p w[3 i..3 i + 2], or Error naming it.
Vec3f direction(const double* w, std::size_t i, const char* name) {
    const double x = w[3 * i], y = w[3 * i + 1], z = w[3 * i + 2];
    const double length = std::sqrt(x * x + y * y + z * z);
    require(std::isfinite(length) && std::abs(length - 1) < 1e-4,
            fmt::format("{}[{}] = ({}, {}, {}) is not a unit vector (length {})", name, i,
                        x, y, z, length),
            "BCSDF");
    return {Float(x), Float(y), Float(z)};
}

Float offset(const double* h, std::size_t i) {
    require(std::isfinite(h[i]) && std::abs(h[i]) <= 1,
            fmt::format("h[{}] = {} is outside [-1, 1]", i, h[i]), "BCSDF");
    return Float(h[i]);
}

Float unit_interval(double u, std::size_t i, const char* name) {
    require(u >= 0 && u < 1, fmt::format("{}[{}] = {} is outside [0, 1)", name, i, u),
            "BCSDF");
    return Float(u);
}

/// A fiber model and the parameters it was built from.
class Bcsdf {
public:
    explicit Bcsdf(const std::string& document) {
        try {
            m_params = io::fiber_from_json(nlohmann::json::parse(document), "parameters");
            m_model =
                std::visit([](const auto& p) { return fiber::make_bcsdf(p); }, m_params);
        } catch (...) {
            raise_as_python(std::current_exception());
        }
    }

    std::string model() const { return std::string(inverse::model_name(m_params)); }

    /// The loom.thread/1 document of the parameters (as a file would hold them).
    std::string document() const {
        return io::fiber_to_json(m_params, nlohmann::ordered_json::object()).dump();
    }

    /// The projected BCSDF (cosine included) at each (h, wo, wi): shape (n, 3).
    Array eval(const Array& h, const Array& wo, const Array& wi) const {
        const std::size_t n = items(h, 1, "h");
        require_same(n, items(wo, 3, "wo"), "wo");
        require_same(n, items(wi, 3, "wi"), "wi");
        Array out({py::ssize_t(n), py::ssize_t(3)});
        double* o = out.mutable_data();
        guarded([&] {
            for (std::size_t i = 0; i < n; ++i) {
                const RGB f = fiber::eval(m_model, offset(h.data(), i),
                                          direction(wo.data(), i, "wo"),
                                          direction(wi.data(), i, "wi"));
                for (int c = 0; c < 3; ++c) o[3 * i + std::size_t(c)] = double(f[c]);
            }
        });
        return out;
    }

    /// sample()'s solid-angle density at each (h, wo, wi): shape (n,).
    Array pdf(const Array& h, const Array& wo, const Array& wi) const {
        const std::size_t n = items(h, 1, "h");
        require_same(n, items(wo, 3, "wo"), "wo");
        require_same(n, items(wi, 3, "wi"), "wi");
        Array out(static_cast<py::ssize_t>(n));
        double* o = out.mutable_data();
        guarded([&] {
            for (std::size_t i = 0; i < n; ++i)
                o[i] = double(fiber::pdf(m_model, offset(h.data(), i),
                                         direction(wo.data(), i, "wo"),
                                         direction(wi.data(), i, "wi")));
        });
        return out;
    }

    /// Directions drawn at each (h, wo) from the random numbers uc and (u0, u1): wi (n,
    /// 3), the BCSDF value there (n, 3), the density (n,) and the lobe (n,: 0 R, 1 TT,
    /// 2 TRT, 3 the residual); a sample that carries no energy has pdf 0, value 0, wi
    /// NaN and lobe -1.
    py::tuple sample(const Array& h, const Array& wo, const Array& uc,
                     const Array& u) const {
        const std::size_t n = items(h, 1, "h");
        require_same(n, items(wo, 3, "wo"), "wo");
        require_same(n, items(uc, 1, "uc"), "uc");
        require_same(n, items(u, 2, "u"), "u");
        Array wi({py::ssize_t(n), py::ssize_t(3)}),
            value({py::ssize_t(n), py::ssize_t(3)});
        Array density(static_cast<py::ssize_t>(n));
        py::array_t<int> lobe(static_cast<py::ssize_t>(n));
        double *w = wi.mutable_data(), *v = value.mutable_data(),
               *p = density.mutable_data();
        int* l = lobe.mutable_data();
        guarded([&] {
            for (std::size_t i = 0; i < n; ++i) {
                const Point2f ui{unit_interval(u.data()[2 * i], i, "u"),
                                 unit_interval(u.data()[2 * i + 1], i, "u")};
                const auto s = fiber::sample(m_model, offset(h.data(), i),
                                             direction(wo.data(), i, "wo"),
                                             unit_interval(uc.data()[i], i, "uc"), ui);
                for (int c = 0; c < 3; ++c) {
                    const std::size_t k = 3 * i + std::size_t(c);
                    w[k] = s ? double(c == 0   ? s->wi.x
                                      : c == 1 ? s->wi.y
                                               : s->wi.z)
                             : NAN;
                    v[k] = s ? double(s->value[c]) : 0.0;
                }
                p[i] = s ? double(s->pdf) : 0.0;
                l[i] = s ? s->lobe : -1;
            }
        });
        return py::make_tuple(wi, value, density, lobe);
    }

private:
    /// Runs \p f without the GIL, turning a loom::Error into loom.Error.
    template <typename F>
    static void guarded(const F& f) {
        std::exception_ptr error;
        {
            py::gil_scoped_release release;
            try {
                f();
            } catch (...) {
                error = std::current_exception();
            }
        }
        if (error) raise_as_python(error);
    }

    inverse::FiberParams m_params;
    fiber::Bcsdf m_model{fiber::ChiangBcsdf<Float, 3>(fiber::ChiangParams<Float, 3>{})};
};

/// The parameters of a loom.thread/1 file (either model), read and validated as the
/// renderer reads them, as the document Bcsdf is built from.
std::string read_fiber_document(const std::string& path) {
    try {
        return io::fiber_to_json(io::read_fiber_file(path),
                                 nlohmann::ordered_json::object())
            .dump();
    } catch (...) {
        raise_as_python(std::current_exception());
    }
}

}  // namespace

void bind_bcsdfs(py::module_& m) {
    m.def("read_fiber_document", &read_fiber_document, py::arg("path"));
    py::class_<Bcsdf>(m, "Bcsdf",
                      "A fiber model built from a loom.thread/1 document (use "
                      "loom.ChiangBcsdf or loom.ThreadBcsdf).")
        .def(py::init<const std::string&>(), py::arg("document"))
        .def_property_readonly("model", &Bcsdf::model)
        .def("_document", &Bcsdf::document)
        .def("_eval", &Bcsdf::eval, py::arg("h"), py::arg("wo"), py::arg("wi"))
        .def("_pdf", &Bcsdf::pdf, py::arg("h"), py::arg("wo"), py::arg("wi"))
        .def("_sample", &Bcsdf::sample, py::arg("h"), py::arg("wo"), py::arg("uc"),
             py::arg("u"));
}

}  // namespace loom::python
