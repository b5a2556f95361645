#include <memory>
#include <string>

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>

namespace loom {

namespace {
std::unique_ptr<tbb::global_control> g_thread_limit;
}

void set_thread_count(int n) {
    require(n >= 0, "thread count must be >= 0, got " + std::to_string(n), "--threads");
    g_thread_limit.reset();
    if (n > 0)
        g_thread_limit = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, std::size_t(n));
}

int thread_count() {
    return int(
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

}  // namespace loom
