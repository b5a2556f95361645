#pragma once

#include <cstdint>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

namespace loom {

/// \brief Limits every later parallel_for to \p n worker threads (`--threads N`).
/// \p n = 0 restores the default: all hardware threads. Throws Error for n < 0.
void set_thread_count(int n);

/// The number of threads parallel_for may use now.
int thread_count();

/// \brief Calls \p body(unit) once for every unit in [0, n_units), in parallel.
///
/// Units are the granularity of determinism: a body must derive all its randomness from
/// its unit index (Rng(seed, unit)) and write its result to a slot owned by that unit, so
/// that results never depend on the thread count or the schedule. Combine per-unit
/// results afterwards in unit order.
template <typename Body>
void parallel_for(std::uint64_t n_units, const Body& body) {
    tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, n_units, 1),
                      [&](const tbb::blocked_range<std::uint64_t>& range) {
                          for (std::uint64_t unit = range.begin(); unit != range.end();
                               ++unit)
                              body(unit);
                      });
}

}  // namespace loom
