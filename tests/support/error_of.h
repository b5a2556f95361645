#pragma once

// The loom::Error that a call throws, for tests of error messages.

#include <gtest/gtest.h>

#include <loom/core/error.h>

namespace loom::test {

/// The Error that \p f throws; a test failure (and an empty Error) if it throws none.
template <typename F>
Error error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no Error thrown";
    return Error("");
}

}  // namespace loom::test
