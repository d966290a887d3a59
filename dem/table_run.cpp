#include "dem/table_run.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <cmath>

namespace demlab::dem {

std::string contact_name(const Scene& scene, const Contact& c) {
    return fmt::format("{}-{}", scene.bodies[static_cast<std::size_t>(c.a)].id, scene.id_b(c));
}

namespace {

bool near(double a, double b) {
    return a == b || std::abs(a - b) <= 1e-12 * std::abs(b);
}

std::string form_mismatch(const table::NormalForm& have, const table::NormalForm& want) {
    std::string out;
    auto add = [&](const char* name, double h, double w) {
        if (!near(h, w))
            out += fmt::format("{}{}: curve {}, scene {}", out.empty() ? "" : "; ", name, h, w);
    };
    add("alpha", have.alpha, want.alpha);
    add("lambda", have.lambda, want.lambda);
    if (want.lambda != 0) {
        add("beta", have.beta, want.beta);
        add("gamma", have.gamma, want.gamma);
    }
    if (have.end != want.end)
        out += fmt::format("{}end rule: curve '{}', scene '{}'", out.empty() ? "" : "; ",
                           table::to_string(have.end), table::to_string(want.end));
    return out;
}

} // namespace

std::vector<std::string> check_tables(const Scene& scene, double dt, const table::TableSet& ts,
                                      bool curve) {
    const char* method = curve ? "table-curve" : "table";
    const bool kind_ok =
        curve ? ts.kind == table::TableSet::Kind::curve : ts.kind == table::TableSet::Kind::motion;
    if (!kind_ok)
        throw InputError(fmt::format("--method {}: the tables given are {}", method,
                                     curve ? "motion tables, expected normalised curves"
                                           : "normalised curves, expected motion tables"));
    const std::size_t n = scene.contacts.size();
    if ((curve ? ts.curves.size() : ts.motion.size()) != n)
        throw InputError(fmt::format("--method {}: {} tables for the {} contacts of {}", method,
                                     curve ? ts.curves.size() : ts.motion.size(), n, scene.source));
    std::vector<std::string> warnings;
    for (std::size_t i = 0; i < n; ++i) {
        const Contact& c = scene.contacts[i];
        const std::string who = contact_name(scene, c);
        const std::string from =
            i < ts.sources.size() ? fmt::format(" ({})", ts.sources[i]) : std::string();
        table::Normalisation norm;
        try {
            norm = table::normalise_family(c.law, c.m_eff); // unsupported laws: named error
        } catch (const InputError& e) {
            throw InputError(fmt::format("contact {}{}: {}", who, from, e.what()));
        }
        if (curve) {
            if (!ts.curves[i]) throw InputError("--method table-curve: no curve for " + who);
            const table::CurveFamily* family =
                i < ts.families.size() ? ts.families[i].get() : nullptr;
            if (!norm.speed_free()) {
                if (!family)
                    throw InputError(fmt::format(
                        "the curve for contact {}{} is a single normalised curve, but law '{}' "
                        "of the scene {} has a damping that depends on the impact speed (lambda "
                        "= {:.6g} v0^{:.6g}) and needs a family of curves (`demlab table build "
                        "--curve --vmax V` builds one)",
                        who, from, law_name(c.law), scene.source, norm.form.lambda, norm.exponent));
                std::string m =
                    form_mismatch(family->curves.front().form,
                                  table::NormalForm{norm.form.alpha, norm.form.beta,
                                                    norm.form.gamma, 0.0, norm.form.end});
                if (!near(family->lambda_unit, norm.form.lambda) ||
                    !near(family->exponent, norm.exponent))
                    m += fmt::format("{}lambda: family {} v0^{}, scene {} v0^{}",
                                     m.empty() ? "" : "; ", family->lambda_unit, family->exponent,
                                     norm.form.lambda, norm.exponent);
                if (!m.empty())
                    throw InputError(fmt::format("the curve family for contact {}{} does not "
                                                 "match the scene {}: {}",
                                                 who, from, scene.source, m));
                continue;
            }
            if (family)
                throw InputError(fmt::format("the curve for contact {}{} holds a family of "
                                             "curves, but law '{}' of the scene {} is speed-free",
                                             who, from, law_name(c.law), scene.source));
            const table::NormalForm want = norm.form;
            const std::string m = form_mismatch(ts.curves[i]->form, want);
            if (!m.empty())
                throw InputError(fmt::format("the curve for contact {}{} does not match the "
                                             "scene {}: {}",
                                             who, from, scene.source, m));
            continue;
        }
        if (!ts.motion[i]) throw InputError("--method table: no table for " + who);
        const table::MotionTable& t = *ts.motion[i];
        std::string m = table::mismatch(t.id, table::identify(c.law, c.m_eff));
        if (m.empty() && norm.speed_free() != t.family.empty())
            m = norm.speed_free() ? "the table holds a curve family, the law is speed-free"
                                  : "the table has no curve family, which the law's "
                                    "speed-dependent damping needs";
        if (!(ts.table_dt > 0) || !near(t.dt, ts.table_dt))
            m += fmt::format("{}step: table {} s, the run asked for a table step of {} s",
                             m.empty() ? "" : "; ", t.dt, ts.table_dt);
        if (!m.empty())
            throw InputError(fmt::format("the table for contact {}{} does not match the scene "
                                         "{}: {}",
                                         who, from, scene.source, m));
        const double q = dt / t.dt;
        if (q < 1 - 1e-9)
            warnings.push_back(fmt::format(
                "contact {}: the step {} s is smaller than the table step {} s; each step uses "
                "a scaled fraction of a table step, which loses accuracy (Zhang & Whiten 1998, "
                "Fig. 9)",
                who, dt, t.dt));
        else if (std::abs(q - std::round(q)) > 1e-9)
            warnings.push_back(fmt::format(
                "contact {}: the step {} s is not a whole multiple of the table step {} s; the "
                "remainder of each step is interpolated",
                who, dt, t.dt));
    }
    return warnings;
}

} // namespace demlab::dem
