#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <loom/core/log.h>
#include <loom/core/progress.h>

namespace loom {

void init_logging(Verbosity verbosity) {
    auto logger = spdlog::stderr_logger_mt("loom");
    logger->set_pattern("loom: %^%l%$: %v");
    switch (verbosity) {
        case Verbosity::Quiet:
            logger->set_level(spdlog::level::warn);
            break;
        case Verbosity::Normal:
            logger->set_level(spdlog::level::info);
            break;
        case Verbosity::Verbose:
            logger->set_level(spdlog::level::debug);
            break;
    }
    spdlog::set_default_logger(logger);
    set_progress_enabled(verbosity != Verbosity::Quiet);
}

}  // namespace loom
