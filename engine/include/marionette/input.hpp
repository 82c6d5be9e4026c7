#pragma once
// What Marionette accepts as input, checked before anything is allocated from it: the limits
// (documented with their reasons in docs/limits.md), JSON read with a nesting limit, no
// duplicate keys and every number in range, and a test for UTF-8 text.

#include "marionette/result.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace marionette {

namespace limits {
inline constexpr std::uintmax_t maxInputBytes = 256u << 20; // a URDF, project, stack or mesh file
inline constexpr int maxJsonDepth = 128;                     // nested arrays and objects in one document
inline constexpr std::size_t maxStackTasks = 1000;           // tasks in one stack
inline constexpr std::size_t maxLinks = 200000;              // links of one robot
inline constexpr double maxSampleRateHz = 10000.0;           // a bake's or a clip's sample rate
inline constexpr std::int64_t maxSamples = 10000000;         // samples of one bake, frames of one clip
inline constexpr std::int64_t maxIterations = 100000000;     // a solver's iteration budget
inline constexpr std::size_t maxIkLineBytes = 1u << 20;      // one `ik` query line
} // namespace limits

// Whether `text` is well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool isUtf8(std::string_view text);

// `text` with every byte that is not part of well-formed UTF-8 written as \xNN, for messages.
std::string escapeNonUtf8(std::string_view text);

// "line L, column C" of the byte at `offset` (0-based) in `text`.
std::string lineColumn(std::string_view text, std::size_t offset);

// The checks of parseJson without the parse: nullopt when the shape is fine (the text may still
// be malformed JSON, which the parser then reports).
std::optional<Error> checkJson(std::string_view text, const std::string& file);

// Parses a JSON document after a check of its shape: nesting deeper than limits::maxJsonDepth,
// a key given twice in one object and a number out of the range of a double are errors naming
// the line, the column and the JSON path; malformed JSON names the line and the column.
Result<nlohmann::json> parseJson(std::string_view text, const std::string& file);

// Reads a whole regular file of at most limits::maxInputBytes; `what` names it in messages
// ("URDF file", "project"). Devices, pipes and folders are refused before anything is read.
Result<std::string> readInputFile(const std::string& path, const std::string& what = "file");

// A JSON number as an integer in [low, high]; nullopt for a fraction, a string or a value out
// of range (a double that wrapped or a 64-bit value that does not fit).
std::optional<std::int64_t> integerIn(const nlohmann::json& value, std::int64_t low, std::int64_t high);

} // namespace marionette
