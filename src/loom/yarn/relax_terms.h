#pragma once

// The terms of the yarn relaxation's energy, shared by its two solvers (relax.cpp,
// gauss_newton.cpp); not part of the library's interface.

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <loom/yarn/contact_grid.h>
#include <loom/yarn/patch.h>
#include <loom/yarn/relax.h>

namespace loom::yarn::detail {

/// Node k of yarn y, or its neighbour beyond either end (the translated copy).
inline Eigen::Vector3d node(const PatchYarn& y, long k) {
    const long n = long(y.points.size());
    if (k < 0) return y.points[std::size_t(k + n)] - y.period;
    if (k >= n) return y.points[std::size_t(k - n)] + y.period;
    return y.points[std::size_t(k)];
}

/// Offset into the flat variable vector (3 per node, yarns in order) of every yarn's
/// first node, and the vector's size last.
std::vector<std::size_t> offsets(const Patch& patch);

/// \brief The contact metric of two yarns with elliptical cross-sections (half-width w in
/// the cloth plane, half-height h along its normal z): the scales of x, y and z in which
/// the region that one centerline must keep out of around the other is a ball of radius
/// w_a + w_b, an ellipsoid in the cloth's axes. Its extents along the axes are exact:
/// for yarns side by side (both warp or both weft) w_a + w_b across and h_a + h_b
/// vertically (the Minkowski sum of two ellipses of one aspect, exact in every
/// direction); for a warp (along y) and a weft (along x), h_a + h_b vertically and,
/// across each one, its width plus the other's height (the other yarn steep beside it):
/// w_warp + h_weft along x, w_weft + h_warp along y. Between the axes the ellipsoid falls
/// short of the crossing pair's true sum by a few percent for flat yarns. Every scale is
/// at least 1 (the metric only lengthens distances); all are 1 for round yarns.
inline Eigen::Vector3d contact_scale(const PatchYarn& a, const PatchYarn& b) {
    const double reach = a.half_width + b.half_width;
    const double z = reach / (a.half_height + b.half_height);
    if (a.warp == b.warp) return {1, 1, z};
    const PatchYarn& warp = a.warp ? a : b;
    const PatchYarn& weft = a.warp ? b : a;
    return {reach / (warp.half_width + weft.half_height),
            reach / (weft.half_width + warp.half_height), z};
}

/// The minimum-image difference a - b in the patch's (axis-aligned) lattice.
inline Eigen::Vector3d minimum_image(Eigen::Vector3d d, const Patch& p) {
    const double lx = p.lattice_a.x(), ly = p.lattice_b.y();
    d.x() -= lx * std::round(d.x() / lx);
    d.y() -= ly * std::round(d.y() / ly);
    return d;
}

/// Parameters (s, t) of the closest points p0 + s (p1 - p0), q0 + t (q1 - q0) of two
/// segments (clamped, after Lumelsky 1985).
std::pair<double, double> closest_parameters(const Eigen::Vector3d& p0,
                                             const Eigen::Vector3d& p1,
                                             const Eigen::Vector3d& q0,
                                             const Eigen::Vector3d& q1);

/// The patch's nodes as one vector (3 per node, yarns in order), and back.
Eigen::VectorXd patch_vector(const Patch& patch);
void set_patch_vector(const Eigen::VectorXd& x, Patch& patch);

/// A solver's test before each step: records the largest force of \p g in \p report and
/// says whether to stop, converged (that force below the tolerance) or told to (\p stop
/// set).
bool should_stop(RelaxReport& report, const Eigen::VectorXd& g, const RelaxParams& params,
                 const std::atomic<bool>* stop);

/// Ends a solver's \p report at its last iterate \p x, of energy \p energy and gradient
/// \p g (converged if its largest force is below the tolerance), and writes \p x into
/// \p patch.
void finish(RelaxReport& report, const Eigen::VectorXd& x, double energy,
            const Eigen::VectorXd& g, const RelaxParams& params, Patch& patch);

/// \brief One pair of segments in contact: segment a.index -> a.index + 1 of yarn
/// a.yarn and likewise b, closest at parameters s and t (for yarns side by side, one
/// segment's first node and the other segment: s or t is 0), \p delta inside the
/// contact distance. The contact distance's gradient with respect to the closest point on
/// a is \p normal (minus that for the point on b), so the pair's energy k delta^3 / 3 has
/// gradient -k delta^2 normal (1 - s), ... at the four nodes.
struct Touch {
    NodeRef a, b;
    double s = 0, t = 0, delta = 0;
    Eigen::Vector3d normal;
    double weight = 1;  ///< the energy is weight k delta^3 / 3
};

/// patch_energy() that also lists the touching pairs (grid rows in order) in \p touches.
double patch_energy(const Patch& patch, const std::vector<std::vector<double>>& rest,
                    const RelaxParams& params, std::vector<double>* grad,
                    std::vector<Touch>* touches);

}  // namespace loom::yarn::detail
