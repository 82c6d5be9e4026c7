#pragma once
// SHA-256 (FIPS 180-4), used to notice that a project's URDF changed since it was saved.

#include "marionette/result.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace marionette {

// Incremental hashing: update() any number of times, then digest() once.
class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t size);
    void update(std::string_view text) { update(text.data(), text.size()); }
    std::array<std::uint8_t, 32> digest();

private:
    void compress(const std::uint8_t* block);
    std::array<std::uint32_t, 8> m_state;
    std::array<std::uint8_t, 64> m_block{};
    std::size_t m_blockSize = 0;
    std::uint64_t m_totalBytes = 0;
};

// Lowercase hexadecimal digest of `data` (64 characters).
std::string sha256Hex(std::string_view data);

// Digest of a file's bytes; the error names the file.
Result<std::string> sha256OfFile(const std::string& path);

} // namespace marionette
