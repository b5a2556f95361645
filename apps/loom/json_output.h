#pragma once

#include <string>

namespace loom::app {

/// \brief A command's JSON document, written where the user asked: to `--out`
/// (atomically), else to standard output. When a plot needs the document and there is no
/// `--out`, it goes to a temporary file instead, deleted when this object goes away.
class JsonOutput {
public:
    /// \param tag names the temporary file ("sim2d" -> loom-sim2d-<pid>.json).
    JsonOutput(const std::string& text, const std::string& out, bool for_plot,
               const std::string& tag);
    ~JsonOutput();
    JsonOutput(const JsonOutput&) = delete;
    JsonOutput& operator=(const JsonOutput&) = delete;

    /// The file holding the document (empty when it went to standard output).
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
    bool m_temporary = false;
};

}  // namespace loom::app
