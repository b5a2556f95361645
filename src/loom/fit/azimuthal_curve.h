#pragma once

#include <array>
#include <span>
#include <vector>

namespace loom::fit {

// The azimuthal model curve of the supplement (sec. 1.3): a lobe-decomposed model
// evaluated at H offsets h uniformly spaced across the width, its lobes weighted and
// averaged over h, compared bin by bin with a sim2d histogram.
//
// Bins. A sim2d histogram has N bins over the exit azimuth phi_s in [-pi, pi). The models
// work in the relative azimuth dphi = pi - phi_s (fiber_frame.h,
// sim2d_phi_to_bcsdf_dphi), so sim2d bin k, [-pi + k w, -pi + (k+1) w) with w = 2pi/N,
// is the dphi interval (pi - (k+1) w, pi - k w] = [j w, (j+1) w] for j = N - 1 - k: the
// models' bins are [j w, (j+1) w] on [0, 2 pi], dphi taken modulo 2 pi. Masses are exact
// bin integrals of each lobe (differences of its distribution function), so narrow
// lobes are compared fairly with the histogram.
//
// Symmetry. h -> -h mirrors every lobe (Phi(p, -h) = -Phi(p, h), equal weights), so
// only the H/2 offsets h_k = (2k + 1)/H > 0 are evaluated and the mirror image is added.

/// Per-incidence geometry of the H offsets: lobe deflections, chords and Fresnel.
struct AzimuthalGeometry {
    /// \param theta_i_deg longitudinal incidence, in (-90, 90)
    /// \param eta         fiber index (places the lobes; Bravais index for theta_i)
    /// \param bins        N, the histogram's bin count (>= 4)
    /// \param heights     H, the offsets across the width (even, >= 2)
    AzimuthalGeometry(double theta_i_deg, double eta, int bins, int heights = 1000);

    double theta_i_deg;
    double eta;
    int bins;
    double bin_width;
    int heights;
    std::vector<double> h;                          ///< the H/2 positive offsets
    std::array<std::vector<double>, 3> deflection;  ///< Phi(p, gamma_o, gamma_t), wrapped
    std::vector<double> chord;                      ///< one chord's 3D length, in radii
    std::vector<double> fresnel;  ///< reflectance at cos theta_i cos gamma_o
};

/// \brief Bin masses (dphi order) of one logistic lobe family averaged over h, and their
/// derivatives with respect to the logistic scale s and to sigma_a.
struct LobeMasses {
    std::vector<double> mass;       ///< (1/H) sum_h w(h) N_bin(s; Phi_p(h))
    std::vector<double> d_scale;    ///< d mass / d s
    std::vector<double> d_sigma_a;  ///< (1/H) sum_h dw/dsigma_a N_bin
};

/// \brief The trimmed logistic of scale \p s (0 < s) around lobe p's deflection, weighted
/// per offset by \p weight (and \p d_weight = its sigma_a derivative), integrated over
/// each bin and averaged over the H offsets.
LobeMasses logistic_lobe_masses(const AzimuthalGeometry& geometry, int p, double s,
                                std::span<const double> weight,
                                std::span<const double> d_weight);

/// Bin masses (dphi order) and d/d sigma of a Gaussian of standard deviation \p sigma
/// centred on dphi = 0 (straight back towards the light), trimmed to [-pi, pi] and
/// renormalised.
void backscatter_gaussian_masses(int bins, double sigma, std::vector<double>& mass,
                                 std::vector<double>& d_sigma);

/// Bin masses (dphi order) of the uniform density 1 / (2 x) on |dphi| < x (x = pi: the
/// whole circle, x = pi/2: the back half-plane).
std::vector<double> uniform_masses(int bins, double half_width);

}  // namespace loom::fit
