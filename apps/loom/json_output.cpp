#include "json_output.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>
#include <unistd.h>

#include <loom/core/atomic_file.h>

namespace loom::app {

JsonOutput::JsonOutput(const std::string& text, const std::string& out, bool for_plot,
                       const std::string& tag)
    : m_path(out) {
    if (!out.empty()) {
        write_file_atomic(out, text);
    } else if (!for_plot) {
        std::fputs(text.c_str(), stdout);
    } else {
        m_path = (std::filesystem::temp_directory_path()
                  / fmt::format("loom-{}-{}.json", tag, ::getpid()))
                     .string();
        write_file_atomic(m_path, text);
        m_temporary = true;
    }
}

JsonOutput::~JsonOutput() {
    std::error_code ignored;
    if (m_temporary) std::filesystem::remove(m_path, ignored);
}

}  // namespace loom::app
