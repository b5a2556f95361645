#include <cstdio>
#include <mutex>
#include <string>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <loom/core/error_line.h>
#include <loom/core/log.h>
#include <loom/core/progress.h>

namespace loom {

namespace {

/// Standard error, with every message passed through printable(): what a file put into a
/// warning (a NUL, an escape sequence) reaches the terminal as visible escapes. Debug and
/// info messages may span lines by design (a drawdown, a table); warnings and errors are
/// one line each.
class PrintableStderrSink final : public spdlog::sinks::base_sink<std::mutex> {
protected:
    void sink_it_(const spdlog::details::log_msg& msg) override {
        const std::string payload =
            printable(std::string_view(msg.payload.data(), msg.payload.size()),
                      msg.level < spdlog::level::warn);
        spdlog::details::log_msg safe = msg;
        safe.payload = payload;
        spdlog::memory_buf_t line;
        formatter_->format(safe, line);
        std::fwrite(line.data(), 1, line.size(), stderr);
    }
    void flush_() override { std::fflush(stderr); }
};

}  // namespace

void init_logging(Verbosity verbosity) {
    auto logger =
        std::make_shared<spdlog::logger>("loom", std::make_shared<PrintableStderrSink>());
    logger->set_pattern("loom: %l: %v");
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
    logger->flush_on(spdlog::level::warn);
    spdlog::set_default_logger(logger);
    set_progress_enabled(verbosity != Verbosity::Quiet);
}

}  // namespace loom
