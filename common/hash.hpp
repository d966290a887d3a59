// The one hash of the project: 64-bit FNV-1a (Fowler, Noll, Vo), over bytes.
// Scene hashes, regression definition and law hashes, cache keys and the
// table file's data checksum all use it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace demlab {

inline constexpr std::uint64_t fnv1a64_offset_basis = 14695981039346656037ull;
inline constexpr std::uint64_t fnv1a64_prime = 1099511628211ull;

/// FNV-1a 64 of n bytes at p, continuing from `h` (the offset basis for a
/// fresh digest).
constexpr std::uint64_t fnv1a64(const char* p, std::size_t n,
                                std::uint64_t h = fnv1a64_offset_basis) {
    for (std::size_t i = 0; i < n; ++i) {
        h ^= static_cast<unsigned char>(p[i]);
        h *= fnv1a64_prime;
    }
    return h;
}
constexpr std::uint64_t fnv1a64(std::string_view text) {
    return fnv1a64(text.data(), text.size());
}

/// A digest as 16 lower-case hex digits.
inline std::string hex64(std::uint64_t h) {
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, h >>= 4)
        s[static_cast<std::size_t>(i)] = "0123456789abcdef"[h & 15];
    return s;
}
/// FNV-1a 64 of text, as 16 hex digits.
inline std::string fnv1a_hex(std::string_view text) {
    return hex64(fnv1a64(text));
}

static_assert(fnv1a64("") == 0xcbf29ce484222325ull);
static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
static_assert(fnv1a64("foobar") == 0x85944171f73967e8ull);

} // namespace demlab
