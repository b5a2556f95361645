#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <loom/math/scalar.h>

namespace loom {

/// The plain dual number behind an AutoDiffScalar expression (see PlainScalar).
template <typename D>
struct PlainScalar<Eigen::AutoDiffScalar<D>> {
    using type =
        Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject>;
};

/// \brief Forward-mode dual number with \p N derivative components, on double.
///
/// Every model templated on its scalar type runs on Dual<N> unchanged; that is how fits
/// and inversions get exact gradients (no finite differences).
template <int N>
using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

/// The \p index-th of \p N independent variables, with value \p value.
template <int N>
Dual<N> make_variable(double value, int index) {
    return Dual<N>(value, N, index);
}

/// A constant (all derivatives zero).
template <int N>
Dual<N> make_constant(double value) {
    return Dual<N>(value);
}

}  // namespace loom
