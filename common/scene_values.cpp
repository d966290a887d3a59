// Single TOML values of a scene (scene_detail.hpp): how a value is shown in
// messages, numbers converted with a check and scene names that are
// safe as one path component.
#include "common/scene_values.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace demlab::scene_detail {

namespace {
// A string's text with '"', '\' and control characters escaped as TOML
// writes them, so that a NUL or a newline in a value is visible.
std::string escaped(std::string_view s) {
    std::string out;
    for (char ch : s) {
        auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\')
            out += {'\\', ch};
        else if (c < 0x20 || c == 0x7f)
            out += fmt::format("\\u{:04X}", c);
        else
            out += ch;
    }
    return out;
}

// A float as TOML spells it: 2.0 (never "2", which would read as an
// integer), 1e+16, -0.5, inf, -inf, nan.
std::string float_text(double d) {
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    std::string s = fmt::format("{}", d);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

bool safe_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
}
} // namespace

std::string shown(const toml::node& n) {
    if (auto s = n.value_exact<std::string>()) return fmt::format("the string \"{}\"", escaped(*s));
    if (auto i = n.value_exact<std::int64_t>()) return fmt::format("the integer {}", *i);
    if (auto d = n.value_exact<double>()) return "the float " + float_text(*d);
    if (auto b = n.value_exact<bool>()) return *b ? "the boolean true" : "the boolean false";
    if (auto a = n.as_array()) return fmt::format("an array of {} element(s)", a->size());
    if (n.is_table()) return "a table";
    return "a date/time";
}

std::optional<double> exact_double(const toml::node& n) {
    if (auto d = n.value_exact<double>()) return *d;
    if (auto i = n.value_exact<std::int64_t>()) {
        if (*i < -max_exact_integer || *i > max_exact_integer) return std::nullopt;
        return static_cast<double>(*i);
    }
    return std::nullopt;
}

bool is_safe_name(std::string_view s) {
    if (s.empty() || s.size() > max_name_bytes || s.front() == '.') return false;
    return std::all_of(s.begin(), s.end(), safe_name_char);
}

std::string safe_name_from(std::string_view stem) {
    std::string s(stem.substr(0, max_name_bytes));
    for (char& c : s)
        if (!safe_name_char(c)) c = '_';
    if (s.empty()) return "scene";
    if (s.front() == '.') s.front() = '_';
    return s;
}

} // namespace demlab::scene_detail
