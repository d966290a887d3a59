// Internal to the scene reader (scene_values.cpp): single TOML values shown
// in messages and converted with a check, and safe scene names. Not part of
// the public interface.
#pragma once
#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace demlab::scene_detail {

/// A value as a message shows it: `the string "a\u0000b"`, `the integer 2`,
/// `the float 2.0`, `the float inf`, `the boolean true`, `an array of 3
/// element(s)`, `a table`, `a date/time`. Floats are spelled as TOML reads
/// them back as floats, so "expected an integer, got the float 2.0" does not
/// contradict itself.
std::string shown(const toml::node& n);

/// Integers beyond +-2^53 are not all representable as doubles (toml++'s
/// value<double>() then has no value); the scene refuses them all rather
/// than round some.
inline constexpr std::int64_t max_exact_integer = std::int64_t{1} << 53;
inline constexpr std::string_view exact_integer_rule =
    "exactly representable as a double (|integer| <= 2^53 = 9007199254740992; write larger "
    "values as floats, e.g. 1e16)";

/// A float, or an integer within +-2^53, as a double; nullopt for any other
/// node (a string, an integer beyond 2^53, ...).
std::optional<double> exact_double(const toml::node& n);

/// A scene name is one path component of the output folders: 1 to 100 bytes
/// of ASCII letters, digits, '_', '-' and '.', not starting with '.' (so
/// never ".", "..", a hidden folder, a separator, a NUL or a control
/// character).
inline constexpr std::size_t max_name_bytes = 100;
inline constexpr std::string_view safe_name_rule =
    "1 to 100 letters (a-z, A-Z), digits, '_', '-' or '.', not starting with '.'";
bool is_safe_name(std::string_view s);

/// The file stem made safe (the default name, which the user did not
/// write): each unsafe byte becomes '_', a leading '.' too, cut to 100
/// bytes; "scene" when empty.
std::string safe_name_from(std::string_view stem);

} // namespace demlab::scene_detail
