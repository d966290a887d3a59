// Internal to the scene reader (scene_reader.cpp reads the TOML tables,
// scene_validate.cpp resolves contacts and checks the scene as a whole).
// Not part of the public interface: include common/scene.hpp instead.
#pragma once
#include "common/scene.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace demlab::scene_detail {

/// Throws InputError("SOURCE:LINE: what").
[[noreturn]] void fail(const std::string& source, long line, const std::string& what);

/// The candidate closest to `word` (edit distance), when it is close enough
/// to be a plausible typo; empty otherwise.
std::string closest(std::string_view word, std::span<const std::string_view> candidates);

/// A [[contact]] table as written, before its ids are resolved.
struct ContactDecl {
    long line = 0;       // line of the [[contact]] header
    std::string context; // how messages name it: [[contact]] A-B, or #N while an id is unknown
    // exactly one of pair / rule is set
    std::optional<std::pair<std::string, std::string>> pair;
    long pair_line = 0;
    std::string rule; // "all-body-pairs" or "bodies-with-wall"
    long rule_line = 0;
    std::string wall; // for "bodies-with-wall"
    long wall_line = 0;
    Law law;
    std::optional<double> target_restitution;
    std::optional<double> calibration_speed;
};

/// The scene being read, with the source lines that messages point to.
struct Draft {
    Scene scene;
    std::vector<long> body_line; // line of each [[body]] header
    std::vector<long> wall_line;
    std::vector<ContactDecl> contacts;
};

/// Checks ids, resolves pairs and rules into scene.contacts (with m_eff and
/// r_eff), and checks the initial configuration (overlaps without contact).
void resolve(Draft& draft);

} // namespace demlab::scene_detail
