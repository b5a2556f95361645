#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <loom/inverse/invert.h>
#include <loom/render/image.h>
#include <loom/serve/cloth_settings.h>
#include <loom/yarn/weave_draft.h>

namespace loom::serve {

/// What a cloth is made of, resolved from its settings' names: the draft and the two
/// thread families' fiber models.
struct ClothInputs {
    yarn::WeaveDraft draft;
    inverse::FiberParams warp, weft;
};

/// \brief One cloth rendered progressively on its own thread: the draft woven at the
/// settings' density and thickness (yarn::weave), laid on the cylinder or flat
/// (predict::cloth_scene), then rendered in passes of 1, 2, 4 and then 8 samples per
/// pixel (seeds 1, 2, ...), the image the mean of the passes so far, up to 1024 samples.
/// Destroying the job stops it within a pass's tile.
class ClothJob {
public:
    ClothJob(const ClothSettings& settings, ClothInputs inputs);
    ~ClothJob();
    ClothJob(const ClothJob&) = delete;
    ClothJob& operator=(const ClothJob&) = delete;

    struct Status {
        std::string stage = "weaving";  ///< weaving, rendering, done or failed
        int samples = 0;                ///< per pixel, in the image
        double seconds = 0;             ///< since the job started
        std::string error;              ///< why it failed (the one-line error text)
    };
    Status status() const;
    /// status() once the image has more than \p samples samples, the job has ended, or
    /// \p timeout has passed.
    Status wait_for(int samples, std::chrono::milliseconds timeout) const;

    /// The image so far; nullopt before the first pass.
    std::optional<render::Image> image() const;
    /// The woven patch from above (top_view); nullopt before it is woven.
    std::optional<render::Image> top() const;

private:
    void run(ClothSettings settings, ClothInputs inputs);
    void set_stage(const std::string& stage);

    mutable std::mutex m_mutex;
    mutable std::condition_variable m_changed;
    Status m_status;
    std::optional<render::Image> m_image, m_top;
    std::chrono::steady_clock::time_point m_start = std::chrono::steady_clock::now();
    std::atomic<bool> m_stop{false};
    std::thread m_thread;  ///< last: starts once the members above exist
};

}  // namespace loom::serve
