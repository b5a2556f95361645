#pragma once

#include <vector>

#include <loom/render/image.h>

namespace loom::render {

/// \brief A highlight band across a render of a cylinder (supplement Fig. 12: its width
/// set by the yarns' slope, its edge by the longitudinal roughness), measured on the
/// luminance profile across the image.
struct HighlightBand {
    int first = 0, last = 0;   ///< the columns the cylinder covers (inclusive)
    double peak = 0;           ///< column of the profile's maximum (sub-pixel)
    double base = 0, top = 0;  ///< diffuse level (the profile's 10th percentile) and peak
    /// Full width at half of (top - base) above the base, in pixels, and as a fraction
    /// of the cylinder's width in the image.
    double width = 0, relative_width = 0;
    /// The band's edge: the 10-90 % rise of its flanks, 2.563 sigma, where sigma is the
    /// blur of the box-shaped band that fits the profile best (a box of uniformly spread
    /// slopes blurred by a Gaussian, the roughness, on a straight pedestal; least squares
    /// over the band and a band width on each side), in pixels and as a fraction of the
    /// cylinder's width. Fitted rather than read off the 10 % and 90 % crossings: on a
    /// cloth the band stands on the sheen around it, where the 10 % level lies, and the
    /// crossings of a noisy profile move by pixels from seed to seed.
    double edge = 0, relative_edge = 0;
};

/// \brief The luminance profile of \p image across its columns: the mean Rec. 709
/// luminance of the rows in [row0, row1).
std::vector<double> column_profile(const Image& image, int row0, int row1);

/// \brief The highlight band of \p profile: the cylinder is the widest run of columns
/// brighter than twice the mean of the outer 4 % of columns on each side (the
/// background); on it, the base is the 10th percentile, the band the run around the
/// maximum above half-way from base to top (its ends interpolated between columns), and
/// its edge fitted as HighlightBand::edge says. Throws Error when no such run exists or
/// the band reaches the cylinder's edge.
HighlightBand measure_band(const std::vector<double>& profile);

}  // namespace loom::render
