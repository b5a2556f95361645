#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <loom/yarn/weave_draft.h>

namespace loom::io {

/// A WIF file's draft and what was odd about the file.
struct WifDocument {
    yarn::WeaveDraft draft;             ///< name = [TEXT] Title, else the file's stem
    std::vector<std::string> warnings;  ///< "file:line: ..." for each quirk accepted
};

/// \brief Reads a Weaving Information File (WIF 1.0-1.2, the 1997 specification; see
/// docs/weave.md) into a drawdown: warp end i is over pick j when a shaft it is threaded
/// on is raised for the pick, from [TIEUP] + [TREADLING] or directly from [LIFTPLAN]
/// (preferred if both are present); a sinking shed ([WEAVING] Rising Shed=false) lists
/// lowered shafts.
///
/// Like weaving software it accepts, with a warning: 0-based indices, CRLF line ends,
/// unknown and PRIVATE sections, colour indices missing from the table (white), tie-ups
/// and treadlings naming more treadles than [WEAVING] declares, thread counts missing or
/// disagreeing with the data, LIFTPLAN and TREADLING together. Colours become linear RGB
/// (the table's values are sRGB within [COLOR PALETTE] Range); spacing and thickness
/// become millimetres from the section's Units (decipoints, inches, centimeters).
///
/// Throws Error naming file:line for a line that is neither a section header, a comment
/// nor key=value, and for a value that is not the number or list its key needs; Error
/// naming the file when it cannot be read, has no [WIF] section, or no drawdown
/// (threading and treadling or lift plan).
WifDocument read_wif_file(const std::filesystem::path& path);

}  // namespace loom::io
