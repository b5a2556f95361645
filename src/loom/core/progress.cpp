#include <algorithm>
#include <cstdio>

#include <unistd.h>

#include <loom/core/progress.h>

namespace loom {

namespace {
std::atomic<bool> g_progress_enabled{true};
std::mutex g_observer_mutex;
ProgressObserver g_observer;

ProgressObserver current_observer() {
    std::lock_guard lock(g_observer_mutex);
    return g_observer;
}

std::string format_seconds(double s) {
    char buf[32];
    if (s < 60)
        std::snprintf(buf, sizeof buf, "%.0fs", s);
    else if (s < 3600)
        std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else
        std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
    return buf;
}
}  // namespace

void set_progress_enabled(bool enabled) {
    g_progress_enabled = enabled;
}

void set_progress_observer(ProgressObserver observer) {
    std::lock_guard lock(g_observer_mutex);
    g_observer = std::move(observer);
}

ProgressBar::ProgressBar(std::string label, std::uint64_t total)
    : m_label(std::move(label)),
      m_total(std::max<std::uint64_t>(total, 1)),
      m_enabled(g_progress_enabled && isatty(STDERR_FILENO)),
      m_observer(current_observer()),
      m_start(std::chrono::steady_clock::now()),
      m_last_draw(m_start) {}

ProgressBar::~ProgressBar() {
    finish();
}

void ProgressBar::advance(std::uint64_t n) {
    std::uint64_t done = m_done.fetch_add(n, std::memory_order_relaxed) + n;
    if (!m_enabled && !m_observer) return;
    // Redraw from whichever thread gets the lock; the others skip rather than wait.
    std::unique_lock lock(m_draw_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    auto now = std::chrono::steady_clock::now();
    if (now - m_last_draw < std::chrono::milliseconds(100)) return;
    m_last_draw = now;
    draw(done, false);
}

void ProgressBar::finish() {
    std::lock_guard lock(m_draw_mutex);
    if (m_finished) return;
    m_finished = true;
    draw(m_done.load(), true);
}

void ProgressBar::draw(std::uint64_t done, bool final) {
    if (m_observer) m_observer(m_label, std::min(done, m_total), m_total);
    if (!m_enabled) return;
    double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    std::string line =
        progress_line(m_label, double(done) / double(m_total), elapsed, final);
    std::fprintf(stderr, "\r%s%s", line.c_str(), final ? "\n" : "");
    std::fflush(stderr);
}

std::string progress_line(const std::string& label, double fraction,
                          double elapsed_seconds, bool final) {
    constexpr int width = 30;
    fraction = std::clamp(fraction, 0.0, 1.0);
    std::string bar(width, ' ');
    std::fill_n(bar.begin(), int(fraction * width), '=');
    std::string time =
        final || fraction <= 0
            ? format_seconds(elapsed_seconds)
            : "ETA " + format_seconds(elapsed_seconds * (1 - fraction) / fraction);
    char pct[16];
    std::snprintf(pct, sizeof pct, "%5.1f%%", 100 * fraction);
    return label + " [" + bar + "] " + pct + " " + time + "   ";
}

}  // namespace loom
