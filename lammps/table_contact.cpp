// Table contacts for LAMMPS (table_contact.hpp).
#include "lammps/table_contact.hpp"

#include "common/errors.hpp"
#include "common/law_registry.hpp"

#include <fmt/format.h>

#include <map>
#include <type_traits>

namespace demlab::lammps {
namespace {

// The relative slack of table::mismatch's comparison (common/table_file.cpp).
bool same(double a, double b) {
    return a == b || std::abs(a - b) <= 1e-12 * std::abs(b);
}

std::string build_line(const table::MotionTable& t) {
    std::string s = fmt::format("demlab table build --law {}", t.id.law);
    for (const auto& [name, value] : t.id.params)
        s += fmt::format(" --{} {}", name, value);
    return s;
}

} // namespace

std::size_t table_word(std::span<const std::string> words) {
    for (std::size_t k = 0; k < words.size(); ++k)
        if (words[k] == "table") return k;
    return words.size();
}

TableContact read_table_contact(const std::string& where, const std::string& file,
                                const std::optional<Law>& given) {
    TableContact tc;
    tc.file = file;
    try {
        tc.table = std::make_shared<const table::MotionTable>(table::read_motion_table(file));
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: keyword 'table' expects a motion table file written by "
                                     "`demlab table build` (without --curve): {}",
                                     where, e.what()));
    }
    const table::MotionTable& t = *tc.table;
    const LawInfo* info = find_law(t.id.law);
    if (!info)
        throw InputError(fmt::format("{}: table {}: its law '{}' is not one of demlab's ({})",
                                     where, file, t.id.law, law_names()));
    if (given) {
        std::string m = table::mismatch(t.id, table::identify(*given, t.id.m_eff));
        for (std::size_t p = m.find(", scene "); p != std::string::npos; p = m.find(", scene ", p))
            m.replace(p, 8, ", given ");
        if (!m.empty())
            throw InputError(fmt::format("{}: table {} was built for another law than the one "
                                         "given: {} (expected the given law; rebuild it with {} "
                                         "..., or leave the law words out to use the table's)",
                                         where, file, m, "demlab table build --law"));
        tc.law = *given;
    } else {
        std::map<std::string, double> values;
        for (const auto& [name, value] : t.id.params)
            values[name] = value;
        tc.law = info->make(values, t.id.end);
    }
    return tc;
}

double mass_power(const Law& law) {
    return std::visit(
        [](const auto& l) -> double {
            using L = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<L, Tsuji> || std::is_same_v<L, Hertz>)
                return 2.0; // 1 / (alpha - 1), alpha = 1.5
            else if constexpr (std::is_same_v<L, PowerLaw>)
                return l.alpha != 1 ? 1 / (l.alpha - 1) : 0.0;
            else if constexpr (std::is_same_v<L, General>)
                return l.c == 0 && l.alpha != 1 ? 1 / (l.alpha - 1) : 0.0;
            else
                return 0.0;
        },
        law);
}

Served serve(const std::string& where, const TableContact& tc, double m_lo, double m_hi) {
    const double m = tc.table->id.m_eff;
    Served s{tc.lookup.get(), 1 / m, 0.0};
    if (!(m_lo > 0) || (same(m_lo, m) && same(m_hi, m))) return s; // no atoms, or the table's mass
    const std::string masses = m_lo == m_hi ? fmt::format("{:.17g} kg", m_lo)
                                            : fmt::format("{:.17g} to {:.17g} kg", m_lo, m_hi);
    const std::string rebuild =
        fmt::format("build a table for their mass ({} --mass M --dt {:g} ...)",
                    build_line(*tc.table), tc.table->dt);
    const double p = mass_power(tc.law);
    if (p == 0)
        throw InputError(fmt::format(
            "{}: table {}: expected pairs of the table's effective mass {:.17g} kg, but these "
            "have {}, and the normal form of law '{}' depends on the effective mass; {}",
            where, tc.file, m, masses, tc.table->id.law, rebuild));
    if (!(m_lo <= m * (1 + 1e-12) && m <= m_hi * (1 + 1e-12)))
        throw InputError(fmt::format(
            "{}: table {}: expected pairs whose effective masses span the table's {:.17g} kg "
            "(a polydisperse pair is scaled onto it), but these have {}; {}",
            where, tc.file, m, masses, rebuild));
    s.power = p;
    return s;
}

std::string prepare_lookup(TableContact& tc, double h) {
    tc.lookup = std::make_shared<const dem::MotionLookup>(tc.table, h);
    const double dt = tc.table->dt, q = h / dt;
    if (q < 1 - 1e-9)
        return fmt::format("table {}: the step {} s is smaller than the table step {} s (Zhang "
                           "& Whiten 1998, Fig. 9: accuracy is lost)",
                           tc.file, h, dt);
    if (std::abs(q - std::round(q)) > 1e-9)
        return fmt::format("table {}: the step {} s is not a whole multiple of the table step "
                           "{} s; the remainder is interpolated",
                           tc.file, h, dt);
    return {};
}

} // namespace demlab::lammps
