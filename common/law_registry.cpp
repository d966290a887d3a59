// The registry of contact laws (law_registry.hpp): one row per law type,
// everything else generated from the type's params list.
#include "common/law_registry.hpp"

#include "common/errors.hpp"

#include <array>
#include <string>
#include <type_traits>
#include <vector>

namespace demlab {
namespace {

template <class L, std::size_t I = 0>
constexpr std::size_t index_in_law() {
    static_assert(I < std::variant_size_v<Law>, "law type missing from the Law variant");
    if constexpr (std::is_same_v<std::variant_alternative_t<I, Law>, L>)
        return I;
    else
        return index_in_law<L, I + 1>();
}

template <class L>
constexpr auto specs = [] {
    std::array<ParamSpec, L::params.size()> out{};
    for (std::size_t i = 0; i < out.size(); ++i) {
        const auto& p = L::params[i];
        out[i] = {p.name, p.unit, p.description, p.default_value, p.positive, p.damping};
    }
    return out;
}();

template <class L>
Law make(const std::map<std::string, double>& values, EndRule end) {
    L l{};
    for (const auto& p : L::params) {
        auto it = values.find(std::string(p.name));
        if (it == values.end())
            throw InputError("internal: law parameter '" + std::string(p.name) + "' missing");
        l.*p.member = it->second;
    }
    l.end = end;
    return l;
}

template <class L>
double get(const Law& law, std::size_t i) {
    return std::get<L>(law).*L::params.at(i).member;
}

template <class L>
Law set(const Law& law, std::size_t i, double value) {
    L l = std::get<L>(law);
    l.*L::params.at(i).member = value;
    return l;
}

/// What a registry row says beyond the law type.
struct RowText {
    std::string_view formula;
};

template <DescribedLaw L>
constexpr LawInfo row(RowText text) {
    return {.name = L::name,
            .formula = text.formula,
            .params = specs<L>,
            .index = index_in_law<L>(),
            .make = make<L>,
            .get = get<L>,
            .set = set<L>};
}

constexpr std::array registry = {
    row<Linear>({.formula = "F = k x + c v"}),
    row<Hertz>({.formula = "F = k x^1.5"}),
    row<PowerLaw>({.formula = "F = k x^alpha"}),
    row<Tsuji>({.formula = "F = k x^1.5 + a sqrt(m k) x^0.25 v"}),
    row<KuwabaraKono>({.formula = "F = k x^1.5 + c x^0.5 v"}),
    row<General>({.formula = "F = k x^alpha + c x^beta v^gamma"}),
};

// Every law type has exactly one row (a type added to Law without a row, or
// a row twice, fails here).
constexpr bool one_row_per_type() {
    if (registry.size() != std::variant_size_v<Law>) return false;
    for (std::size_t i = 0; i < registry.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (registry[i].index == registry[j].index || registry[i].name == registry[j].name)
                return false;
    return true;
}
static_assert(one_row_per_type(), "law_registry.cpp: one row per type of Law");

constexpr std::array<std::size_t, std::variant_size_v<Law>> row_of_type = [] {
    std::array<std::size_t, std::variant_size_v<Law>> out{};
    for (std::size_t r = 0; r < registry.size(); ++r)
        out[registry[r].index] = r;
    return out;
}();

template <class L>
const Param<L>* damping_param() {
    for (const auto& p : L::params)
        if (p.damping) return &p;
    return nullptr;
}

} // namespace

std::span<const LawInfo> law_registry() {
    return registry;
}

const LawInfo* find_law(std::string_view name) {
    for (const auto& info : registry)
        if (info.name == name) return &info;
    return nullptr;
}

const LawInfo& law_info(const Law& law) {
    return registry[row_of_type[law.index()]];
}

std::string law_names() {
    std::string s;
    for (const auto& info : registry) {
        if (!s.empty()) s += ", ";
        s += info.name;
    }
    return s;
}

std::string damped_law_names() {
    std::string s;
    for (const auto& info : registry)
        for (const ParamSpec& p : info.params)
            if (p.damping) {
                if (!s.empty()) s += ", ";
                s += info.name;
            }
    return s;
}

std::vector<std::pair<std::string_view, double>> law_params(const Law& law) {
    const LawInfo& info = law_info(law);
    std::vector<std::pair<std::string_view, double>> out;
    for (std::size_t i = 0; i < info.params.size(); ++i)
        out.emplace_back(info.params[i].name, info.get(law, i));
    return out;
}

std::optional<double> damping_of(const Law& law) {
    return std::visit(
        [](const auto& l) -> std::optional<double> {
            using L = std::decay_t<decltype(l)>;
            if (const Param<L>* p = damping_param<L>()) return l.*p->member;
            return std::nullopt;
        },
        law);
}

Law with_damping(const Law& law, double value) {
    return std::visit(
        [value](auto l) -> Law {
            using L = decltype(l);
            const Param<L>* p = damping_param<L>();
            if (!p)
                throw InputError(std::string("law '") + std::string(L::name) +
                                 "' has no damping parameter");
            l.*p->member = value;
            return l;
        },
        law);
}

} // namespace demlab
