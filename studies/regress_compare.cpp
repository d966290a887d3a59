// Regression cases: bands, definition hashes, staleness, classification.
#include "common/law_registry.hpp"
#include "studies/regress.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>

namespace demlab::studies::regress {

Band derive_band(double value, double reference_error, const BandRule& rule) {
    if (!std::isfinite(value)) return {nan, nan, false};
    const double mag = std::abs(value);
    const double r = std::isfinite(reference_error) ? std::abs(reference_error) : 0.0;
    double w = rule.relative * mag + r;
    bool capped = false;
    if (rule.tolerance || rule.abs_tolerance) {
        const double cap = rule.tolerance.value_or(0.0) * mag + rule.abs_tolerance.value_or(0.0);
        if (cap < w) w = cap, capped = true;
    }
    return {std::max(0.0, value - w), value + w, capped};
}

std::string Golden::scene_file() const {
    namespace fs = std::filesystem;
    fs::path p(scene_path);
    if (p.is_absolute()) return p.string();
    return (fs::path(file).parent_path() / p).lexically_normal().string();
}

namespace {

std::string vec(const Vec3& v) {
    return fmt::format("({},{},{})", v[0], v[1], v[2]);
}

std::string pair_name(const Scene& s, const Contact& c) {
    return s.bodies.at(static_cast<std::size_t>(c.a)).id + "-" + s.id_b(c);
}

} // namespace

std::string law_parameters(const Contact& c) {
    // The registry name as written, then the law as the kernel evaluates it
    // (kernel_law: hertz is the power law with alpha = 1.5) with every
    // parameter of its params list, so a change of any one makes the
    // golden case stale.
    const Law kernel = std::visit([](const auto& l) -> Law { return kernel_law(l); }, c.law);
    const LawInfo& info = law_info(kernel);
    std::string s = fmt::format("{} ({})", law_name(c.law), info.name);
    for (std::size_t i = 0; i < info.params.size(); ++i) {
        const ParamSpec& p = info.params[i];
        if (c.target_restitution && p.damping)
            s += fmt::format(" {}=calibrated", p.name);
        else
            s += fmt::format(" {}={}", p.name, info.get(kernel, i));
    }
    s += end_rule(c.law) == EndRule::force ? " end=force" : " end=overlap";
    if (c.target_restitution) {
        s += fmt::format(" restitution={}", *c.target_restitution);
        s += c.calibration_speed ? fmt::format(" impact_speed={}", *c.calibration_speed)
                                 : std::string(" impact_speed=first");
    }
    return s;
}

std::string definition_hash(const Scene& s) {
    std::string t = fmt::format("dim={} end={} sample={} g={}\n", s.dimension, s.end_time,
                                s.sample_dt, vec(s.gravity));
    for (const Body& b : s.bodies)
        t += fmt::format("body {} m={} r={} x={} v={}\n", b.id, b.mass, b.radius, vec(b.x),
                         vec(b.v));
    for (const Wall& w : s.walls)
        t += fmt::format("wall {} p={} n={} hw={}\n", w.id, vec(w.point), vec(w.normal),
                         w.half_width);
    for (const Contact& c : s.contacts)
        t += fmt::format("contact {} {}\n", pair_name(s, c), c.b_is_wall ? "wall" : "body");
    return fnv1a_hex(t);
}

std::vector<ContactRecord> contact_records(const Scene& s) {
    std::vector<ContactRecord> out;
    for (const Contact& c : s.contacts) {
        ContactRecord r;
        r.a = s.bodies.at(static_cast<std::size_t>(c.a)).id;
        r.b = s.id_b(c);
        r.law = std::string(law_name(c.law));
        r.parameters = law_parameters(c);
        r.hash = fnv1a_hex(r.parameters);
        out.push_back(std::move(r));
    }
    return out;
}

std::vector<std::string> stale_reasons(const Golden& g, const Scene& s) {
    std::vector<std::string> why;
    if (definition_hash(s) != g.definition_hash)
        why.push_back(fmt::format("scene {} changed (bodies, walls, times or pairs): definition "
                                  "{} was {}",
                                  g.scene_file(), definition_hash(s), g.definition_hash));
    const auto now = contact_records(s);
    if (now.size() != g.contacts.size()) {
        why.push_back(fmt::format("scene has {} contact(s), {} when recorded", now.size(),
                                  g.contacts.size()));
        return why;
    }
    for (std::size_t i = 0; i < now.size(); ++i) {
        const ContactRecord& a = g.contacts[i];
        const ContactRecord& b = now[i];
        if (a.a != b.a || a.b != b.b)
            why.push_back(fmt::format("contact {} is {}-{}, was {}-{}", i, b.a, b.b, a.a, a.b));
        else if (a.hash != b.hash)
            why.push_back(fmt::format("law of contact {}-{} changed: now \"{}\", was \"{}\"", b.a,
                                      b.b, b.parameters, a.parameters));
    }
    return why;
}

const char* to_string(Status s) {
    switch (s) {
    case Status::ok:
        return "ok";
    case Status::improved:
        return "improved";
    case Status::regressed:
        return "regressed";
    case Status::stale:
        return "stale";
    }
    return "?";
}

FigureCheck classify(const Figure& recorded, std::optional<double> now) {
    FigureCheck f;
    f.name = recorded.name;
    f.unit = recorded.unit;
    f.old_value = recorded.value;
    f.band = recorded.band;
    f.new_value = now.value_or(nan);
    const bool was = std::isfinite(recorded.value);
    const bool is = now && std::isfinite(*now);
    if (!now) {
        f.status = Status::regressed;
        f.note = "not measured any more";
    } else if (!was && !is) {
        f.status = Status::ok; // not measurable then, not measurable now
    } else if (!is) {
        f.status = Status::regressed;
        f.note = "no longer measurable";
    } else if (!was) {
        f.status = Status::regressed;
        f.note = "measurable now, not when recorded: re-record";
    } else if (*now > f.band.hi) {
        f.status = Status::regressed;
    } else if (*now < f.band.lo) {
        f.status = Status::improved;
    }
    return f;
}

CaseResult compare(const Golden& g, const std::vector<Figure>& now) {
    CaseResult r;
    r.file = g.file;
    r.scene_id = g.scene_id;
    r.method = g.method;
    r.dt = g.dt;
    std::map<std::string, double> by_name;
    for (const Figure& f : now)
        by_name.emplace(f.name, f.value);
    bool improved = false, regressed = false;
    for (const Figure& rec : g.figures) {
        auto it = by_name.find(rec.name);
        FigureCheck c =
            classify(rec, it == by_name.end() ? std::nullopt : std::optional<double>(it->second));
        improved |= c.status == Status::improved;
        regressed |= c.status == Status::regressed;
        r.figures.push_back(std::move(c));
    }
    r.status = regressed ? Status::regressed : improved ? Status::improved : Status::ok;
    return r;
}

} // namespace demlab::studies::regress
