#pragma once

// Internal to loom_io: how the C decoders' errors reach C++. libjpeg and libpng report a
// fatal error through a callback that must not return; an exception must not unwind
// through their C frames, so the callback copies the message and longjmps back to
// guarded(), whose caller throws. Not part of the module's interface.

#include <csetjmp>
#include <cstdio>

namespace loom::io::detail {

/// Where a C decoder's error callback jumps back to, and its message.
struct ErrorJump {
    std::jmp_buf back;
    char message[256] = "";
};

/// Copies \p message into \p jump and jumps back to the guarded() call that armed it.
[[noreturn]] inline void jump_back(ErrorJump& jump, const char* message) {
    std::snprintf(jump.message, sizeof jump.message, "%s", message);
    std::longjmp(jump.back, 1);
}

/// \brief Runs \p calls (calls into the C library, creating nothing with a destructor)
/// and returns true, or false once an error callback jumps back. setjmp is called here,
/// in a frame of its own, so that no local of the caller changes between the setjmp and
/// the jump.
template <typename Calls>
[[gnu::noinline]] bool guarded(ErrorJump& jump, const Calls& calls) {
    if (setjmp(jump.back) != 0) return false;
    calls();
    return true;
}

}  // namespace loom::io::detail
