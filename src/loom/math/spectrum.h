#pragma once

#include <array>

#include <loom/math/scalar.h>

namespace loom {

/// \brief N colour channels with component-wise arithmetic: Spectrum<T, 3> is RGB,
/// Spectrum<T, 1> a monochrome quantity. Scattering models are templated on N so that the
/// same code evaluates one channel (fits against a grey simulation, benchmarks) or three.
template <typename T, int N>
struct Spectrum {
    std::array<T, N> c{};

    constexpr Spectrum() = default;
    constexpr explicit Spectrum(T v) { c.fill(v); }
    template <typename... Ts>
    requires(sizeof...(Ts) == N && N > 1) constexpr Spectrum(Ts... vs) : c{T(vs)...} {}

    constexpr T operator[](int i) const { return c[i]; }
    constexpr T& operator[](int i) { return c[i]; }

#define LOOM_SPECTRUM_OP(op)                                  \
    constexpr Spectrum operator op(const Spectrum& o) const { \
        Spectrum r;                                           \
        for (int i = 0; i < N; ++i) r.c[i] = c[i] op o.c[i];  \
        return r;                                             \
    }                                                         \
    constexpr Spectrum operator op(const T& s) const {        \
        Spectrum r;                                           \
        for (int i = 0; i < N; ++i) r.c[i] = c[i] op s;       \
        return r;                                             \
    }                                                         \
    constexpr Spectrum& operator op##=(const Spectrum& o) {   \
        return *this = *this op o;                            \
    }                                                         \
    constexpr Spectrum& operator op##=(const T& s) {          \
        return *this = *this op s;                            \
    }
    LOOM_SPECTRUM_OP(+)
    LOOM_SPECTRUM_OP(-)
    LOOM_SPECTRUM_OP(*)
    LOOM_SPECTRUM_OP(/)
#undef LOOM_SPECTRUM_OP

    friend constexpr Spectrum operator*(const T& s, const Spectrum& v) {
        return v * s;
    }
    constexpr bool operator==(const Spectrum&) const = default;

    /// Mean over channels; the pdf weight of a channel-dependent quantity.
    constexpr T average() const {
        T sum = c[0];
        for (int i = 1; i < N; ++i) sum += c[i];
        return sum / T(N);
    }
    constexpr T max_component() const {
        T m = c[0];
        for (int i = 1; i < N; ++i)
            if (value_of(c[i]) > value_of(m)) m = c[i];
        return m;
    }
    constexpr bool is_black() const {
        for (int i = 0; i < N; ++i)
            if (value_of(c[i]) != 0) return false;
        return true;
    }
};

template <typename T, int N>
Spectrum<T, N> exp(const Spectrum<T, N>& s) {
    using std::exp;
    Spectrum<T, N> r;
    for (int i = 0; i < N; ++i) r.c[i] = exp(s.c[i]);
    return r;
}

/// Rec. 709 luminance of linear RGB.
template <typename T>
constexpr T luminance(const Spectrum<T, 3>& s) {
    return T(0.2126) * s[0] + T(0.7152) * s[1] + T(0.0722) * s[2];
}

using RGB = Spectrum<Float, 3>;

}  // namespace loom
