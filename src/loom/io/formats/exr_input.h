#pragma once

// Internal to loom_io: a check of OpenEXR bytes before OpenEXR reads them. Not part of
// the module's interface.

#include <string>
#include <string_view>

namespace loom::io::detail {

/// \brief Throws Error("cannot read the image: corrupt or truncated EXR file (...)",
/// \p where) when a header
/// attribute of an OpenEXR file (magic 76 2f 31 01) declares a size that is negative or
/// runs past the end of the file; other bytes pass unchecked.
///
/// OpenEXR 3.1 allocates (and clears) an attribute's declared size, up to 2 GiB, before
/// it finds the data missing: a few hundred bytes then cost seconds and gigabytes (found
/// by fuzz/fuzz_exr). The headers are walked as the file format lays them out: after the
/// magic number and the version field, attributes of a NUL-terminated name and type, a
/// little-endian 32-bit size and the value; a NUL ends a header and, in a multi-part
/// file, an empty header ends the list.
void check_exr_input(std::string_view bytes, const std::string& where);

}  // namespace loom::io::detail
