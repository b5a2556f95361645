#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include <loom/math/spectrum.h>
#include <loom/yarn/weave_draft.h>

namespace loom::yarn {

/// \brief One yarn of a periodic patch: a closed-up polyline whose last point continues
/// into the first point translated by \c period (the yarn leaving the patch goes on as
/// its translated copy).
struct PatchYarn {
    bool warp = true;  ///< warp yarns run along y, weft yarns along x
    int thread = 0;    ///< end (warp) or pick (weft) index in the draft
    RGB color{1};
    /// The cross-section is an ellipse: half its width in the cloth plane and half its
    /// height along the cloth normal (z), mm; half_height <= half_width.
    double half_width = 0, half_height = 0;
    std::vector<Eigen::Vector3d> points;  ///< centerline nodes, mm
    /// Where the draft puts the yarn across its length (x of a warp end, y of a pick),
    /// mm: the reed's slot its mean position is held to (NaN: free).
    double lane = std::numeric_limits<double>::quiet_NaN();
    Eigen::Vector3d period;  ///< lattice translation along the yarn
};

/// A periodic patch of woven yarns: tiles the plane with lattice vectors a and b.
struct Patch {
    Eigen::Vector3d lattice_a, lattice_b;  ///< along the weft (x) and the warp (y), mm
    std::vector<PatchYarn> yarns;          ///< warp yarns first, then weft yarns
};

/// How the initial patch is laid out.
struct PatchLayout {
    int ends = 0, picks = 0;     ///< patch size in threads (0: the draft's size)
    int nodes_per_crossing = 8;  ///< centerline nodes between two crossings
    /// Height of a yarn above / below the cloth mid-plane where it crosses over / under,
    /// as a fraction of the sum of the two crossing yarns' radii over two (1: touching).
    double crimp = 1.0;
    /// Yarn height / width: 1 for round yarns, less for yarns flattened by the weave; 0
    /// (the default): as round as the draft leaves room for (section_room).
    double flatness = 0;
};

/// The largest half-heights (mm) with which a draft's warp and weft yarns interlace.
struct SectionRoom {
    double warp = 0, weft = 0;
};

/// \brief Where a yarn passes from over to under between two neighbouring threads of
/// the other family (half-widths w, centres p apart) lying at the heights their
/// crossings set, it fits between them in the contact metric of relax.h when
/// w + h <= p / sqrt(3), h its own half-height: the plain weave's jamming limit of round
/// yarns (crimp shared equally; Peirce 1937), generalised to flattened ones. Each
/// family's room is the least p / sqrt(3) - w over the neighbouring pairs of the other
/// family: threads of half their spacing stay round, thicker ones must flatten, as real
/// yarns spread in a dense cloth.
SectionRoom section_room(const WeaveDraft& draft);

/// \brief The initial patch of \p draft (tiled to the requested size): warp end i at
/// x = its cumulative spacing, pick j at y likewise, each yarn a smooth curve that passes
/// over or under every crossing per the drawdown, at height +-crimp (h_warp + h_weft) /
/// 2 with h the half-heights; yarn half-width half the thread's thickness, half-height
/// that times the flatness, or with flatness 0 the room section_room() finds (within
/// [0.1, 1] of the half-width). Throws Error for sizes outside [1, 512]
/// and for sizes that are not whole multiples of the draft (the patch would not tile).
Patch initial_patch(const WeaveDraft& draft, const PatchLayout& layout);

}  // namespace loom::yarn
