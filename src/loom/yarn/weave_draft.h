#pragma once

#include <string>
#include <vector>

#include <loom/math/spectrum.h>

namespace loom::yarn {

/// \brief A weave draft reduced to what the yarn geometry needs: the interlacement
/// (drawdown) and, per thread, colour, spacing and thickness.
///
/// Orientation: warp end i runs along y at x = i (end 0 at the left), weft pick j runs
/// along x at y = j (pick 0 at the bottom, woven first). A Z (right-hand) twill's
/// diagonal then rises to the right: warp_over(i, j) == warp_over(i + 1, j + 1).
struct WeaveDraft {
    int ends = 0;   ///< warp threads
    int picks = 0;  ///< weft threads
    /// [pick * ends + end]: 1 where the warp end lies over the pick (face side up).
    std::vector<unsigned char> warp_over;
    std::vector<RGB> warp_colors, weft_colors;  ///< per end / per pick, linear [0, 1]
    /// Centre-to-centre spacing and diameter per thread, in millimetres.
    std::vector<double> warp_spacing, warp_thickness, weft_spacing, weft_thickness;
    std::string name;  ///< "plain", "twill:2/2", the WIF file's title, ...

    bool over(int end, int pick) const {
        return warp_over[std::size_t(pick) * ends + end];
    }

    /// Throws Error if the sizes disagree, a dimension is outside [1, 10000], or a
    /// spacing or thickness is not positive and finite.
    void validate() const;
};

/// The smallest tile (ends x picks) that the interlacement repeats with.
struct Repeat {
    int ends = 0, picks = 0;
    /// The draft holds a whole number of repeats in both directions.
    bool whole = true;
};

/// \brief The minimal periodic tile of the interlacement: the smallest p with column
/// end == column end + p for every end that has a partner (and likewise rows). WIF files
/// do not store it.
Repeat minimal_repeat(const WeaveDraft& draft);

/// \brief A built-in draft, one repeat, with white threads of spacing 1 mm and thickness
/// 0.5 mm (round yarns interlace in a plain weave only if the spacing is at least sqrt(3)
/// times their thickness):
///   plain;  basket (2/2 basket, or basket:N for N x N);
///   twill:U/D[:z|:s] (U ends up, D down per pick, Z = right-hand (default) or S);
///   satin:N[:M] (N-shaft warp-faced satin with move M, coprime with N, default 2 for 5,
///   3 for 8, else the smallest valid move).
/// Throws Error (where: "--pattern") for anything else.
WeaveDraft builtin_draft(const std::string& spec);

/// Threads per centimetre across the warp (ends) and the weft (picks): a cloth's
/// density, as sett is given (silk 60-150, cotton and rayon plain weaves 15-40).
struct Density {
    double ends = 0, picks = 0;
};

/// The draft's density: 10 mm over its mean warp and weft spacings.
Density density(const WeaveDraft& draft);

/// \p asked with each 0 replaced by \p draft's own density in that direction.
Density resolved(const Density& asked, const WeaveDraft& draft);

/// Throws Error (where: "--density") unless both densities are finite and in [0.1,
/// 1000] per cm.
void validate(const Density& d);

/// \brief \p draft woven at \p target: each family's spacings and thicknesses scaled
/// alike (the cover factor kept), so that its mean spacing is 10 / density mm. Throws
/// Error as validate(const Density&) does.
WeaveDraft at_density(const WeaveDraft& draft, const Density& target);

/// \brief \p draft with every thread \p ratio times as thick as its spacing (Peirce's
/// cover of each family; 0.5 for the built-ins, near 1 for a closed cloth). Throws Error
/// (where: "--thickness") unless \p ratio is finite and in [0.05, 1.5].
WeaveDraft with_thickness(const WeaveDraft& draft, double ratio);

/// The sub-draft of \p repeat's size taken from the draft's lower-left corner.
WeaveDraft crop(const WeaveDraft& draft, const Repeat& repeat);

/// The drawdown as text, top pick first: 'X' where the warp is over, '.' where the weft
/// is (for logs and tests).
std::string drawdown_text(const WeaveDraft& draft);

}  // namespace loom::yarn
