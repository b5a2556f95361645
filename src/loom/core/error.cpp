#include <cstdio>
#include <cstdlib>

#include <loom/core/error.h>

namespace loom {

namespace {
std::string join(const std::string& what, const std::string& where) {
    return where.empty() ? what : what + " (" + where + ")";
}
}  // namespace

Error::Error(std::string what, std::string where)
    : std::runtime_error(join(what, where)),
      m_message(std::move(what)),
      m_where(std::move(where)) {}

std::string Error::text() const {
    return join(m_message, m_where);
}

namespace detail {
void dcheck_failed(const char* expr, const char* file, int line) {
    std::fprintf(stderr, "loom: internal check failed: %s (%s:%d)\n", expr, file, line);
    std::abort();
}
}  // namespace detail

}  // namespace loom
