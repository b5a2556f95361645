#include <csignal>

#include <loom/core/interrupt.h>

namespace loom {

namespace {
std::atomic<bool> g_interrupted{false};
struct sigaction g_previous;

extern "C" void on_interrupt(int) {
    g_interrupted.store(true);
    std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C stops at once
}
}  // namespace

InterruptGuard::InterruptGuard() {
    g_interrupted = false;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &g_previous);
}

InterruptGuard::~InterruptGuard() {
    sigaction(SIGINT, &g_previous, nullptr);
}

void request_interrupt() {
    g_interrupted.store(true);
}

const std::atomic<bool>& InterruptGuard::flag() const {
    return g_interrupted;
}

}  // namespace loom
