#pragma once

#include <exception>
#include <string>
#include <string_view>

namespace loom {

// The one way Loom reports a failure to a person: a single line on standard error,
// `loom: error: <what> (<where>)`. Whatever a file or flag put into the message (a NUL,
// a newline, a terminal escape, bytes that are not UTF-8) is escaped on the way out, so
// the line is always one line, always whole, and never drives the terminal.

/// \brief \p text made safe for one terminal line. Printable ASCII and well-formed UTF-8
/// are kept; the control bytes and DEL become C escapes (`\n`, `\r`, `\t`, `\0`, `\e`,
/// `\x7f`), a backslash is kept as it is, and every byte that does not belong to a
/// well-formed UTF-8 sequence becomes `\xNN`. With \p keep_newlines, '\n' is kept (for
/// log messages that are tables by design); error lines never keep it.
std::string printable(std::string_view text, bool keep_newlines = false);

/// \brief The text of the error line for \p e:
/// - loom::Error: its text(), "what (where)";
/// - std::filesystem::filesystem_error: the failed operation and its cause, with the
///   path as the where ("cannot create directories: Permission denied (/proc/x)");
/// - std::bad_alloc: "out of memory" with a hint that the input asks for too much;
/// - std::ios_base::failure: "input/output error: <what>";
/// - anything else: "internal error: <what>" (a bug in Loom: please report it).
std::string describe(const std::exception& e);

/// \brief describe() for whatever \p e holds, including exceptions that are not
/// std::exceptions ("internal error: unknown exception").
std::string describe(const std::exception_ptr& e);

/// \brief Writes `loom: error: <printable(text)>` and a newline to standard error in a
/// single write: the one function through which the command line reports an error.
void print_error(std::string_view text);

}  // namespace loom
