#pragma once

#include <loom/math/spectrum.h>
#include <loom/math/vec.h>

namespace loom::fiber {

/// \brief A direction drawn from a fiber or thread BCSDF.
///
/// \c value is the projected BCSDF at (wo, wi) exactly as eval() returns it, so the
/// sample weight is value / pdf; for a non-absorbing fiber that weight is 1 in every
/// channel.
template <typename T, int N>
struct BcsdfSample {
    Spectrum<T, N> value;
    Vec3<T> wi;
    T pdf;
    /// The lobe p that was sampled (0 = R, 1 = TT, 2 = TRT, 3 = residual).
    int lobe;
};

}  // namespace loom::fiber
