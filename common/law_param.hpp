// A contact law's parameter as data. Each law type in laws.hpp lists its
// parameters in `static constexpr std::array params`; the registry
// (law_registry.cpp) generates from that list everything that reads or
// writes a parameter by name: building a law from a scene's keys, the
// damping parameter, `scene check`'s printing, table identities and the
// regress contact hash. check_params() turns a list that misses a member or
// is inconsistent into a compile error.
#pragma once
#include <cstddef>
#include <optional>
#include <string_view>

namespace demlab {

/// One parameter of law type L: its scene key, the member that holds it,
/// SI unit, one-line description, default (when the key may be omitted),
/// its range and whether it is the damping parameter (the one restitution
/// calibration solves for; at most one per law).
template <class L>
struct Param {
    std::string_view name;
    double L::*member = nullptr;
    std::string_view unit;
    std::string_view description;
    std::optional<double> default_value{};
    bool positive = true; // must be > 0 (otherwise >= 0)
    bool damping = false;
};

namespace law_detail {

/// The layout of a law with N double parameters and its end rule: a law
/// whose size differs has a member its params list does not name.
template <std::size_t N, class End>
struct Shape {
    double values[N];
    End end;
};

} // namespace law_detail

/// True when L::params names distinct members with distinct, non-empty
/// names, marks at most one damping parameter (which may be 0), and covers
/// every double member of L (by size: L is exactly its parameters plus the
/// end rule).
template <class L>
consteval bool check_params() {
    constexpr auto& ps = L::params;
    int dampings = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps[i].name.empty() || ps[i].unit.empty() || ps[i].description.empty() ||
            ps[i].member == nullptr)
            return false;
        if (ps[i].damping && (++dampings > 1 || ps[i].positive)) return false;
        for (std::size_t j = 0; j < i; ++j)
            if (ps[i].name == ps[j].name || ps[i].member == ps[j].member) return false;
    }
    return sizeof(L) == sizeof(law_detail::Shape<ps.size(), decltype(L{}.end)>);
}

} // namespace demlab
