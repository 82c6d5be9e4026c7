#pragma once
// Atomic saves: the new bytes go to a temporary file in the destination's folder, are flushed
// and fsync'ed, and the temporary file is renamed over the destination, so a crash mid-save
// leaves either the old file or the new one, never a mix.

#include "marionette/result.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace marionette {

// Writes `bytes` to `path` atomically. Returns an error naming the file when any step fails;
// the previous file is then untouched and the temporary file removed.
std::optional<Error> writeFileAtomically(const std::string& path, std::string_view bytes);

// The whole file as bytes; the error names the file.
Result<std::string> readWholeFile(const std::string& path);

} // namespace marionette
