#include <cmath>

#include <loom/core/timer.h>
#include <loom/yarn/weave.h>

namespace loom::yarn {

Weave weave(const WeaveDraft& draft, const WeaveOptions& options) {
    Weave w;
    WeaveDraft woven = draft;
    RelaxParams params = options.relax;
    if (options.density.ends > 0 || options.density.picks > 0) {
        const Density own = density(draft), target = resolved(options.density, draft);
        woven = at_density(draft, target);
        params = at_scale(params,
                          std::sqrt(own.ends / target.ends * own.picks / target.picks));
    }
    if (options.thickness != 0) woven = with_thickness(woven, options.thickness);
    w.repeat = minimal_repeat(woven);
    w.draft = crop(woven, w.repeat);
    w.patch = initial_patch(w.draft, options.layout);
    if (options.relax_patch) {
        const Timer timer;
        w.relax = relax(w.patch, params, options.stop, options.progress);
        w.relax_seconds = timer.seconds();
    }
    w.plies = ply_patch(w.patch, options.plies);
    w.complete = !(options.stop && options.stop->load());
    return w;
}

}  // namespace loom::yarn
