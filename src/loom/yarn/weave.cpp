#include <loom/core/timer.h>
#include <loom/yarn/weave.h>

namespace loom::yarn {

Weave weave(const WeaveDraft& draft, const WeaveOptions& options) {
    Weave w;
    w.repeat = minimal_repeat(draft);
    w.draft = crop(draft, w.repeat);
    w.patch = initial_patch(w.draft, options.layout);
    if (options.relax_patch) {
        const Timer timer;
        w.relax = relax(w.patch, options.relax, options.stop);
        w.relax_seconds = timer.seconds();
        if (options.stop && options.stop->load()) return w;
    }
    w.plies = ply_patch(w.patch, options.plies);
    w.complete = true;
    return w;
}

}  // namespace loom::yarn
