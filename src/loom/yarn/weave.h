#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include <loom/yarn/patch.h>
#include <loom/yarn/patch_plies.h>
#include <loom/yarn/relax.h>
#include <loom/yarn/weave_draft.h>

namespace loom::yarn {

/// How weave() lays out, relaxes and plies a patch.
struct WeaveOptions {
    PatchLayout layout;
    /// The cloth's density (at_density; 0 for either: the draft's own). The relaxation's
    /// settings are those of the draft's threads; at another density they are
    /// at_scale()'s for threads s times as thick, s the geometric mean of the two
    /// families' scales, so that a cloth woven denser alike in both directions is the
    /// draft's cloth made smaller.
    Density density;
    /// Every thread this many times as thick as its spacing (with_thickness; 0: the
    /// draft's thicknesses).
    double thickness = 0;
    RelaxParams relax;
    PlyLayout plies;
    bool relax_patch = true;  ///< false: keep the initial parametric yarns
    /// Set from another thread to end the relaxation early (weave() is then incomplete).
    const std::atomic<bool>* stop = nullptr;
    /// Called after every accepted step of the relaxation.
    std::function<void(const RelaxStep&)> progress;
};

/// What weave() made, step by step.
struct Weave {
    Repeat repeat;     ///< the draft's minimal repeat
    WeaveDraft draft;  ///< the draft cropped to it, at the density woven
    Patch patch;       ///< the relaxed (or initial) periodic patch
    RelaxReport relax;
    double relax_seconds = 0;
    std::vector<PliedYarn> plies;  ///< per yarn of the patch
    bool complete = false;         ///< false: stopped during the relaxation
};

/// \brief A woven patch from \p draft (supplement sec. 3): the draft at
/// options.density and options.thickness, cropped to its minimal repeat, the initial
/// patch of that repeat (tiled to the layout's size), relaxed to equilibrium unless
/// options.relax_patch is false, and its yarns split into twisted plies. Throws Error for
/// a density, thickness, layout, relaxation or ply setting out of range. If options.stop
/// is set during the relaxation, the patch is the relaxation's best so far, plied as it
/// is (complete false, the report not converged).
Weave weave(const WeaveDraft& draft, const WeaveOptions& options);

}  // namespace loom::yarn
