// Input checks shared by every reader: regular files of bounded size, JSON of bounded depth
// with unique keys and numbers in range, UTF-8 text.

#include "marionette/input.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

namespace fs = std::filesystem;

namespace marionette {

namespace {

// The length of the UTF-8 sequence at text[i], or 0 when it is not well-formed.
std::size_t utf8SequenceAt(std::string_view text, std::size_t i)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    if (lead < 0x80)
        return 1;
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF; // the range of the second byte
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        if (lead == 0xE0)
            low = 0xA0; // no overlong forms
        if (lead == 0xED)
            high = 0x9F; // no surrogates
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        if (lead == 0xF0)
            low = 0x90;
        if (lead == 0xF4)
            high = 0x8F; // at most U+10FFFF
    } else {
        return 0;
    }
    if (i + length > text.size())
        return 0;
    if (byte(i + 1) < low || byte(i + 1) > high)
        return 0;
    for (std::size_t k = 2; k < length; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF)
            return 0;
    return length;
}

// One open array or object while the shape of a JSON text is checked.
struct Frame {
    bool object = false;
    bool expectKey = false;
    std::size_t index = 0;   // arrays: the element being read
    std::string key;         // objects: the member being read
    std::set<std::string> keys;
};

std::string pathOf(const std::vector<Frame>& frames)
{
    std::string path;
    for (const Frame& frame : frames) {
        if (frame.object) {
            if (frame.key.empty() && frame.expectKey)
                continue;
            path += (path.empty() ? "" : ".") + frame.key;
        } else {
            path += "[" + std::to_string(frame.index) + "]";
        }
    }
    return path;
}

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..."
// without the tag and the place, which the caller gives as line and column of the whole text.
std::string parseReason(const std::string& what)
{
    const auto syntax = what.find("syntax error");
    std::string reason = syntax != std::string::npos ? what.substr(syntax) : what;
    if (reason.find("unexpected end of input") != std::string::npos)
        reason = "the text ends too early (truncated?): " + reason;
    return "not valid JSON: " + reason;
}

} // namespace

bool isUtf8(std::string_view text)
{
    for (std::size_t i = 0; i < text.size();) {
        const std::size_t length = utf8SequenceAt(text, i);
        if (length == 0)
            return false;
        i += length;
    }
    return true;
}

std::string escapeNonUtf8(std::string_view text)
{
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const std::size_t length = utf8SequenceAt(text, i);
        if (length == 0) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(text[i]));
            out += hex;
            ++i;
        } else {
            out.append(text.substr(i, length));
            i += length;
        }
    }
    return out;
}

std::string lineColumn(std::string_view text, std::size_t offset)
{
    offset = std::min(offset, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::optional<Error> checkJson(std::string_view text, const std::string& file)
{
    // one pass over the text, without recursion
    std::vector<Frame> frames;
    auto fail = [&](std::size_t offset, const std::string& path, const std::string& reason) {
        return Error{file, lineColumn(text, offset) + (path.empty() ? std::string() : " (" + path + ")"), reason};
    };
    std::size_t i = 0;
    while (i < text.size()) {
        const char c = text[i];
        if (c == '"') {
            const std::size_t start = i;
            bool escaped = false;
            for (++i; i < text.size() && text[i] != '"'; ++i) {
                if (text[i] == '\\') {
                    escaped = true;
                    ++i;
                }
            }
            if (i >= text.size())
                return std::nullopt; // unterminated: the parser names the place
            ++i;
            if (!frames.empty() && frames.back().object && frames.back().expectKey) {
                std::string key(text.substr(start + 1, i - start - 2));
                if (escaped) {
                    try {
                        key = nlohmann::json::parse(text.substr(start, i - start)).get<std::string>();
                    } catch (const nlohmann::json::exception&) {
                        return std::nullopt; // a bad escape: the parser names the place
                    }
                }
                Frame& frame = frames.back();
                frame.expectKey = false;
                frame.key = key;
                if (!frame.keys.insert(key).second)
                    return fail(start, pathOf(frames), "the key '" + escapeNonUtf8(key) + "' appears twice in one object");
            }
            continue;
        }
        if (c == '{' || c == '[') {
            if (static_cast<int>(frames.size()) >= limits::maxJsonDepth)
                return fail(i, pathOf(frames), "arrays and objects nested more than " + std::to_string(limits::maxJsonDepth) + " deep (the limit)");
            Frame frame;
            frame.object = c == '{';
            frame.expectKey = frame.object;
            frames.push_back(std::move(frame));
        } else if (c == '}' || c == ']') {
            if (frames.empty())
                return std::nullopt; // unbalanced: the parser names the place
            frames.pop_back();
        } else if (c == ',') {
            if (!frames.empty()) {
                if (frames.back().object)
                    frames.back().expectKey = true;
                else
                    ++frames.back().index;
            }
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            const std::size_t start = i;
            while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '-' || text[i] == '+' || text[i] == '.' ||
                                       text[i] == 'e' || text[i] == 'E'))
                ++i;
            const std::string token(text.substr(start, i - start));
            errno = 0;
            const double value = std::strtod(token.c_str(), nullptr);
            if (std::isinf(value))
                return fail(start, pathOf(frames), "the number " + token + " is out of the range of a double");
            continue;
        }
        ++i;
    }
    return std::nullopt;
}

Result<nlohmann::json> parseJson(std::string_view text, const std::string& file)
{
    if (auto error = checkJson(text, file))
        return *error;
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& error) {
        // nlohmann counts bytes from 1 and points just past the offending one
        return Error{file, lineColumn(text, error.byte > 0 ? error.byte - 1 : 0), parseReason(error.what())};
    } catch (const nlohmann::json::exception& error) {
        return Error{file, "", std::string("not valid JSON: ") + error.what()};
    }
}

Result<std::string> readInputFile(const std::string& path, const std::string& what)
{
    std::error_code code;
    const fs::file_status status = fs::status(path, code);
    if (code || !fs::exists(status))
        return Error{path, "", "no such file"};
    if (fs::is_directory(status))
        return Error{path, "", "is a folder, not a " + what};
    if (!fs::is_regular_file(status))
        return Error{path, "", "is not a regular file (a device, a pipe or a socket): only regular files are read as a " + what};
    const std::uintmax_t size = fs::file_size(path, code);
    if (code)
        return Error{path, "", "cannot read its size: " + code.message()};
    if (size > limits::maxInputBytes)
        return Error{path, "", "is " + std::to_string(size >> 20) + " MiB, more than the limit of " + std::to_string(limits::maxInputBytes >> 20) +
                                   " MiB for a " + what + " (docs/limits.md)"};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{path, "", "cannot open the file"};
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    if (in.bad() || static_cast<std::uintmax_t>(in.gcount()) != size)
        return Error{path, "", "cannot read the file (it changed while it was read?)"};
    return bytes;
}

std::optional<std::int64_t> integerIn(const nlohmann::json& value, std::int64_t low, std::int64_t high)
{
    if (value.is_number_unsigned()) {
        const std::uint64_t number = value.get<std::uint64_t>();
        if (number > static_cast<std::uint64_t>(high))
            return std::nullopt;
        const auto signedNumber = static_cast<std::int64_t>(number);
        return signedNumber < low ? std::nullopt : std::optional<std::int64_t>(signedNumber);
    }
    if (value.is_number_integer()) {
        const std::int64_t number = value.get<std::int64_t>();
        return number < low || number > high ? std::nullopt : std::optional<std::int64_t>(number);
    }
    if (value.is_number_float()) {
        // a whole number written with a fraction or an exponent, e.g. 1e3; anything beyond 2^53 is no longer exact
        const double number = value.get<double>();
        if (!std::isfinite(number) || std::floor(number) != number || std::abs(number) > 9007199254740992.0)
            return std::nullopt;
        if (number < static_cast<double>(low) || number > static_cast<double>(high))
            return std::nullopt;
        return static_cast<std::int64_t>(number);
    }
    return std::nullopt;
}

} // namespace marionette
