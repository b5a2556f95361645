#pragma once

#include <string>
#include <vector>

#include <loom/core/rng.h>

namespace loom::sim2d {

/// A fiber's cross-section: a circle of radius r centred at (x, y), in the thread's
/// length unit.
struct Circle {
    double x, y, r;
};

/// \brief The cross-section of a thread (DESIGN.md, sim2d geometry): fibers inside a
/// boundary circle of radius R centred at the origin. Fibers never overlap and lie inside
/// the boundary. The single-fiber case is one circle of radius R at the origin.
struct CrossSection {
    double boundary_radius = 10;
    std::vector<Circle> fibers;

    /// Fraction of the boundary disc covered by fibers.
    double packing_fraction() const;
};

/// The single circle: the thread is one fiber of radius \p radius.
CrossSection single_circle(double radius);

/// The most fibers a cross-section may hold.
inline constexpr std::size_t k_max_fibers = 1'000'000;

/// \brief Throws Error at \p where when more than k_max_fibers fibers of radius \p
/// fiber_radius could fit in a thread of radius \p thread_radius, by the ratio of their
/// areas (R / r)^2, an upper bound of the count: the check that comes before a packing
/// allocates anything for them.
void check_fiber_count(double thread_radius, double fiber_radius,
                       const std::string& where);

/// Random sequential addition (supplement sec. 1.2).
struct PackingParams {
    double thread_radius = 10;  ///< R, boundary radius
    double fiber_radius = 1;    ///< r, every fiber's radius; 0 < r <= R
    double gap = 0.05;          ///< d, minimum distance between fiber edges, >= 0
    int attempts = 20000;       ///< M, candidate placements tried
};

/// \brief A random packing: each of the M attempts draws a centre uniform in the disc of
/// radius R - r and keeps it if its edge is at least d from every kept fiber.
/// Throws Error for parameters out of range, including check_fiber_count's.
CrossSection random_packing(const PackingParams& params, Rng& rng);

/// \brief Checks that \p section is usable by the tracer: a positive finite boundary, and
/// fibers with positive radius, inside the boundary and not overlapping. Throws Error
/// naming the first offending fiber (1-based, as in a circles file) and \p where.
void validate(const CrossSection& section, const std::string& where);

}  // namespace loom::sim2d
