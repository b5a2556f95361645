#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace loom {

/// Globally allows (default) or forbids progress bars; `--quiet` forbids them.
void set_progress_enabled(bool enabled);

/// \brief Receives every progress bar's state (its label, work done, total) about ten
/// times a second and once at its end, whether or not the bar is drawn: how an embedding
/// (the Python module) reports progress. Called from whichever thread advanced the bar,
/// one call at a time per bar.
using ProgressObserver = std::function<void(const std::string& label, std::uint64_t done,
                                            std::uint64_t total)>;

/// Installs \p observer (empty: none) for the bars created from now on.
void set_progress_observer(ProgressObserver observer);

/// \brief The text of a progress line: label, bar, percentage and the ETA (or, when
/// \p final, the total time), e.g. "furnace [=====     ]  50.0% ETA 10s".
std::string progress_line(const std::string& label, double fraction,
                          double elapsed_seconds, bool final);

/// \brief A one-line progress bar with rate and ETA for long loops.
///
/// It draws on standard error only when that is a terminal and progress is enabled, so
/// logs and pipes stay clean. advance() is thread-safe and cheap (an atomic add; a redraw
/// at most every 100 ms), so workers of a parallel_for may call it directly.
class ProgressBar {
public:
    /// \param label What is being done ("furnace").
    /// \param total Number of work items the loop will report through advance().
    ProgressBar(std::string label, std::uint64_t total);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    void advance(std::uint64_t n = 1);
    /// Draws the final state and ends the line; called by the destructor if not before.
    void finish();

private:
    void draw(std::uint64_t done, bool final);

    std::string m_label;
    std::uint64_t m_total;
    bool m_enabled;               ///< drawn on the terminal
    ProgressObserver m_observer;  ///< the observer when the bar was made
    bool m_finished = false;
    std::atomic<std::uint64_t> m_done{0};
    std::chrono::steady_clock::time_point m_start;
    std::chrono::steady_clock::time_point m_last_draw;
    std::mutex m_draw_mutex;
};

}  // namespace loom
