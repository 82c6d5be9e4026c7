#pragma once
// Atomic saves: the new bytes go to a temporary file in the destination's folder, are flushed
// and fsync'ed, and the temporary file is renamed over the destination, so a crash mid-save
// leaves either the old file or the new one, never a mix.

#include "marionette/result.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace marionette {

// Writes `bytes` to `path` atomically. Returns an error naming the file when any step fails;
// the previous file is then untouched and the temporary file removed.
std::optional<Error> writeFileAtomically(const std::string& path, std::string_view bytes);

// One file of a save that writes several (a CSV and its .meta.json, a glTF and its .bin).
struct FileContents {
    std::string path;
    std::string_view bytes;
};

// Writes every file to a temporary first, then renames them all with SIGTERM, SIGINT, SIGHUP
// and SIGXFSZ held off, so the files are replaced together: when any write fails none is.
// A temporary is removed on every exit path, those signals included; SIGXFSZ (over the file size
// limit) is ignored, so that such a write fails with EFBIG and is reported.
std::optional<Error> writeFilesAtomically(std::span<const FileContents> files);

// The whole file as bytes; only a regular file of at most limits::maxInputBytes (input.hpp).
Result<std::string> readWholeFile(const std::string& path);

} // namespace marionette
