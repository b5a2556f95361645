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
        w.relax = relax(w.patch, options.relax, options.stop, options.progress);
        w.relax_seconds = timer.seconds();
    }
    w.plies = ply_patch(w.patch, options.plies);
    w.complete = !(options.stop && options.stop->load());
    return w;
}

}  // namespace loom::yarn
