#pragma once

namespace loom::sim2d {

/// The bin of the direction (dx, dy) among \p bins equal bins of its azimuth over
/// [-pi, pi]: (atan2(dy, dx) + pi) / 2pi * bins rounded down, the last bin closed.
int exact_azimuth_bin(float dx, float dy, int bins);

/// exact_azimuth_bin, fast: the angle from an odd polynomial of arctan on [0, 1]
/// (Abramowitz and Stegun 4.4.47, error at most 1.2e-5 rad, measured) reduced to an
/// octant without branches, and atan2 only for a direction within 2e-5 rad of a bin edge
/// (about 0.2 % of directions at 360 bins), so every direction gets exactly the bin
/// exact_azimuth_bin gives it.
int azimuth_bin(float dx, float dy, int bins);

/// The bin of a unit direction whose component along the fibers is \p dz among \p bins
/// equal bins of its longitude over [-pi/2, pi/2].
int theta_bin(float dz, int bins);

}  // namespace loom::sim2d
