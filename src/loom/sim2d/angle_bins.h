#pragma once

#include <cstddef>
#include <cstdint>

namespace loom::sim2d {

/// The bin of the direction (dx, dy) among \p bins equal bins of its azimuth over
/// [-pi, pi]: (atan2(dy, dx) + pi) / 2pi * bins rounded down, the last bin closed.
int exact_azimuth_bin(float dx, float dy, int bins);

/// How near a bin edge (in radians) azimuth_bins() leaves a direction to atan2: more
/// than its polynomial's error (1.2e-5 rad, measured) and float rounding (below 1e-6).
constexpr double azimuth_bin_margin = 3e-5;

/// \brief exact_azimuth_bin of \p n directions, fast: out[j] for (dx[j], dy[j]). The
/// angle comes from an odd polynomial of arctan on [0, 1] (Abramowitz and Stegun
/// 4.4.47) reduced to an octant without branches, 8 directions at a time in float (AVX2
/// where the CPU has it, like the lane tracer), and atan2 only for a direction within
/// azimuth_bin_margin of a bin edge (about 0.3 % of directions at 360 bins): every
/// direction gets exactly the bin exact_azimuth_bin gives it.
void azimuth_bins(const float* dx, const float* dy, std::size_t n, int bins,
                  std::int32_t* out);

/// The bin of a unit direction whose component along the fibers is \p dz among \p bins
/// equal bins of its longitude over [-pi/2, pi/2].
int theta_bin(float dz, int bins);

namespace lanes {

void azimuth_bins_avx2(const float* dx, const float* dy, std::size_t n, int bins,
                       std::int32_t* out);
void azimuth_bins_generic(const float* dx, const float* dy, std::size_t n, int bins,
                          std::int32_t* out);

}  // namespace lanes

}  // namespace loom::sim2d
