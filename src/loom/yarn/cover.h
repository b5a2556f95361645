#pragma once

#include <loom/yarn/patch.h>

namespace loom::yarn {

/// \brief The fraction of the cloth a patch's yarns hide seen from above (its cover
/// factor): points of a grid over one lattice cell, \p per_mm to the millimetre along
/// each side (cell centres), covered where they lie within a yarn's half-width of its
/// centerline projected on the cloth plane (across the yarn's run: x for a warp end, y
/// for a pick), periodic images included. For straight round yarns of diameters d1, d2 at
/// spacings p1, p2 this is Peirce's fabric cover c1 + c2 - c1 c2, c = d / p (up to the
/// grid's step). Throws Error unless the lattice is axis-aligned (what initial_patch
/// makes) and \p per_mm in [1, 10000] with at most 10^8 grid points.
double cover_factor(const Patch& patch, double per_mm);

}  // namespace loom::yarn
