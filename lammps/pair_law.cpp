// pair_coeff words to a demlab law (pair_law.hpp).
#include "lammps/pair_law.hpp"

#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "reference/many.hpp"
#include "reference/solver.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

namespace demlab::lammps {
namespace {

// The prefix of every message: LAMMPS prints it after "ERROR: ".
std::string where(std::string_view law) {
    return law.empty() ? std::string("pair_style demlab: pair_coeff")
                       : fmt::format("pair_style demlab: pair_coeff {}", law);
}

double number(std::string_view law, const std::string& key, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
        throw InputError(fmt::format("{}: keyword '{}' expects a finite number, got '{}'",
                                     where(law), key, text));
    return v;
}

const ParamSpec* param_of(const LawInfo& info, std::string_view key) {
    for (const ParamSpec& p : info.params)
        if (p.name == key) return &p;
    return nullptr;
}

std::string keywords(const LawInfo& info) {
    std::string s;
    for (const ParamSpec& p : info.params)
        s += fmt::format("{} ({}{}), ", p.name, p.unit, p.default_value ? ", optional" : "");
    return s + "end, restitution, speed";
}

// The damping for restitution e at impact speed v, as `demlab run` finds it
// for a detected rule (reference::calibrate_unit_pair).
Law calibrated(const Law& law, double e, double speed, double& achieved) {
    reference::Calibration c;
    c.achieved_restitution = e;
    const Law out = reference::calibrate_unit_pair(law, e, speed, reference::Options{}, &c);
    achieved = c.achieved_restitution;
    return out;
}

} // namespace

PairLaw parse_pair_law(std::span<const std::string> words) {
    if (words.empty())
        throw InputError(fmt::format("{}: expected a law name after the two types (one of {})",
                                     where(""), law_names()));
    const LawInfo* info = find_law(words[0]);
    if (!info)
        throw InputError(fmt::format("{}: unknown law '{}' (expected one of {})", where(""),
                                     words[0], law_names()));
    const std::string_view name = info->name;
    std::map<std::string, double> values;
    EndRule end = EndRule::overlap;
    PairLaw out;
    bool has_speed = false;
    for (std::size_t i = 1; i < words.size(); i += 2) {
        const std::string& key = words[i];
        if (i + 1 >= words.size())
            throw InputError(fmt::format("{}: keyword '{}' needs a value", where(name), key));
        const std::string& text = words[i + 1];
        if (key == "end") {
            if (text == "overlap")
                end = EndRule::overlap;
            else if (text == "force")
                end = EndRule::force;
            else
                throw InputError(fmt::format("{}: keyword 'end' expects overlap or force, got '{}'",
                                             where(name), text));
            continue;
        }
        const double v = number(name, key, text);
        if (key == "restitution") {
            if (!(v > 0 && v < 1))
                throw InputError(
                    fmt::format("{}: keyword 'restitution' expects a value in (0, 1), got {}",
                                where(name), text));
            out.target_restitution = v;
            continue;
        }
        if (key == "speed") {
            if (!(v > 0))
                throw InputError(fmt::format("{}: keyword 'speed' expects an impact speed > 0 "
                                             "(m/s), got {}",
                                             where(name), text));
            out.calibration_speed = v;
            has_speed = true;
            continue;
        }
        const ParamSpec* p = param_of(*info, key);
        if (!p)
            throw InputError(fmt::format("{}: unknown keyword '{}' (expected one of {})",
                                         where(name), key, keywords(*info)));
        if (values.contains(key))
            throw InputError(fmt::format("{}: keyword '{}' given twice", where(name), key));
        if (p->positive ? !(v > 0) : !(v >= 0))
            throw InputError(fmt::format("{}: keyword '{}' expects a value {} 0 ({}), got {}",
                                         where(name), key, p->positive ? ">" : ">=", p->unit,
                                         text));
        values[key] = v;
    }
    if (has_speed && !out.target_restitution)
        throw InputError(
            fmt::format("{}: keyword 'speed' is the calibration speed of 'restitution', which "
                        "is missing",
                        where(name)));
    const ParamSpec* damping = nullptr;
    for (const ParamSpec& p : info->params)
        if (p.damping) damping = &p;
    if (out.target_restitution) {
        if (name != Tsuji::name)
            throw InputError(fmt::format(
                "{}: keyword 'restitution' is calibrated for law tsuji only (its restitution "
                "depends on its damping alone, so one value serves every pair of the two "
                "types); give the damping parameter of {} instead",
                where(name), name));
        if (values.contains(std::string(damping->name)))
            throw InputError(fmt::format("{}: give either '{}' or 'restitution', not both",
                                         where(name), damping->name));
        values[std::string(damping->name)] = 0.0;
    }
    for (const ParamSpec& p : info->params) {
        if (values.contains(std::string(p.name))) continue;
        if (!p.default_value)
            throw InputError(fmt::format("{}: missing keyword '{}' ({}, {})", where(name), p.name,
                                         p.unit, p.description));
        values[std::string(p.name)] = *p.default_value;
    }
    out.law = info->make(values, end);
    if (out.target_restitution)
        out.law = calibrated(out.law, *out.target_restitution, out.calibration_speed,
                             out.achieved_restitution);
    return out;
}

std::string pair_law_words(const Law& law) {
    std::string s(law_name(law));
    for (const auto& [key, value] : law_params(law))
        s += fmt::format(" {} {:.17g}", key, value);
    if (end_rule(law) == EndRule::force) s += " end force";
    return s;
}

} // namespace demlab::lammps
