#pragma once

#include <atomic>

namespace loom {

/// \brief While alive, turns the first Ctrl-C (SIGINT) into a request to stop: flag()
/// becomes true and long loops that watch it finish their current unit of work and
/// return what they have, so finished work can be written. A second Ctrl-C ends the
/// process as usual. The previous handler is restored on destruction.
class InterruptGuard {
public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    const std::atomic<bool>& flag() const;
    bool interrupted() const { return flag().load(); }
};

/// Asks the loops that watch the current InterruptGuard's flag to stop, as a Ctrl-C
/// would: how an embedding cancels a run (the Python module, when its progress callback
/// raises).
void request_interrupt();

/// Thrown by a command after it has written the work finished before a Ctrl-C; the CLI
/// exits with 130 (128 + SIGINT), as shells expect of an interrupted program.
struct Interrupted {};

}  // namespace loom
