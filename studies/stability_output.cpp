// `demlab stability`: the printed tables, stability.csv (+ _limits, _drift)
// and stability.json (studies/stability.hpp).
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "studies/stability.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace demlab::studies::stability {
namespace {

std::string letter(const Outcome& o) {
    if (o.status == "blow-up") return "BLOW";
    if (o.status == "newton") return "NEWT";
    if (o.status == "unsupported") return "refus";
    if (o.status == "non-finite") return "NaN!";
    if (o.status == "no-separation") return "stuck";
    if (o.status == "numerical-error") return "NUM";
    return "ok";
}

std::string num(double x) {
    if (std::isnan(x)) return "-";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return fmt::format("{:.3g}", x);
}

std::vector<std::string> methods_in(const std::vector<Row>& rows) {
    std::vector<std::string> out;
    for (const Row& r : rows)
        if (r.method != "reference" && std::find(out.begin(), out.end(), r.method) == out.end())
            out.push_back(r.method);
    return out;
}

std::string header(const std::string& first, int width, const std::vector<std::string>& ms) {
    std::string s = fmt::format("  {:<{}}", first, width);
    for (const auto& m : ms)
        s += fmt::format(" {:>7}", m);
    return s + "\n";
}

std::string robustness_text(const std::vector<Row>& rows) {
    const auto ms = methods_in(rows);
    std::string s = "1. a = 2, 3, 5, 9 steps per collision: restitution (single collisions), "
                    "ok (scenes), or the failure\n   (BLOW blow-up reported, NEWT Newton failure, "
                    "refus method refused the scene, stuck still in contact at the end, NaN! "
                    "a non-finite output)\n";
    s += header("case", 34, ms);
    std::map<std::pair<std::string, double>, std::map<std::string, const Row*>> grid;
    std::vector<std::pair<std::string, double>> order;
    int nonfinite = 0, failures = 0;
    for (const Row& r : rows) {
        auto key = std::make_pair(r.case_name, r.a);
        if (!grid.count(key)) order.push_back(key);
        grid[key][r.method] = &r;
        nonfinite += !r.outcome.finite || r.outcome.status == "non-finite";
        failures += !r.outcome.ok();
    }
    for (const auto& key : order) {
        s += fmt::format("  {:<34}", fmt::format("{} a={:g}", key.first, key.second));
        for (const auto& m : ms) {
            const Row* r = grid[key][m];
            std::string cell = !r ? "-"
                               : r->outcome.ok() && !std::isnan(r->outcome.restitution)
                                   ? fmt::format("{:.3f}", r->outcome.restitution)
                                   : letter(r->outcome);
            s += fmt::format(" {:>7}", cell);
        }
        s += "\n";
    }
    s += fmt::format("  {} runs, {} failed (each with its message in stability.csv), {} with a "
                     "non-finite output\n",
                     rows.size(), failures, nonfinite);
    std::set<std::string> shown;
    for (const Row& r : rows)
        if (!r.outcome.ok() && shown.insert(r.outcome.status).second)
            s += fmt::format("  e.g. {} ({}, {}, a={:g}): {}\n", r.outcome.status, r.case_name,
                             r.method, r.a, r.outcome.message);
    return s;
}

std::string limits_text(const std::vector<Limit>& ls) {
    std::vector<std::string> cases, ms;
    std::map<std::pair<std::string, std::string>, const Limit*> grid;
    for (const Limit& l : ls) {
        if (std::find(cases.begin(), cases.end(), l.case_name) == cases.end())
            cases.push_back(l.case_name);
        if (std::find(ms.begin(), ms.end(), l.method) == ms.end()) ms.push_back(l.method);
        grid[{l.case_name, l.method}] = &l;
    }
    std::string s = "2. Largest stable step as the smallest stable a = t_c/dt (inf: unstable at "
                    "every a <= 4096; 0: stable down to a = 1)\n";
    for (std::size_t i = 0; i < cases.size(); ++i)
        s += fmt::format("   [{}] {}\n", i + 1, cases[i]);
    s += fmt::format("  {:<12}", "method");
    for (std::size_t i = 0; i < cases.size(); ++i)
        s += fmt::format(" {:>9}", fmt::format("[{}]", i + 1));
    s += fmt::format(" {:>12} {:>10}\n", "theory w*dt", "theory a");
    for (const auto& m : ms) {
        s += fmt::format("  {:<12}", m);
        double theory = nan;
        for (const auto& c : cases) {
            const Limit* l = grid[{c, m}];
            s += fmt::format(" {:>9}", l ? num(l->a_min) : "-");
            if (l && !std::isnan(l->theory_omega_dt)) theory = l->theory_omega_dt;
        }
        const double ta = std::isnan(theory) ? nan
                          : theory == 0      ? std::numeric_limits<double>::infinity()
                                             : std::numbers::pi / theory;
        s += fmt::format(" {:>12} {:>10}\n", num(theory), num(ta));
    }
    return s;
}

std::string sweeps_text(const std::vector<Row>& rows) {
    const auto ms = methods_in(rows);
    std::string s = "3. Sweeps at a = 50: reference solver's largest relative error of e, x_max, "
                    "t_c against the closed form;\n   per method the larger relative error of "
                    "e and x_max (or the failure)\n";
    std::string section;
    for (const Row& r : rows) {
        if (r.section != section) {
            section = r.section;
            s += fmt::format("  -- {}\n", section);
            s += header(fmt::format("{:<40} {:>9}", "case", "reference"), 50, ms);
        }
        if (r.method != "reference") continue;
        const double ref_err = std::max({std::isnan(r.err_restitution) ? 0 : r.err_restitution,
                                         std::isnan(r.err_max_overlap) ? 0 : r.err_max_overlap,
                                         std::isnan(r.err_duration) ? 0 : r.err_duration});
        s += fmt::format("  {:<40} {:>9}", r.case_name,
                         r.outcome.ok() ? (r.ref_source == "closed form" ? num(ref_err) : "(ref)")
                                        : "FAIL");
        for (const auto& m : ms)
            for (const Row& q : rows)
                if (q.case_name == r.case_name && q.method == m)
                    s += fmt::format(
                        " {:>7}",
                        q.outcome.ok()
                            ? num(std::max(q.err_restitution,
                                           std::isnan(q.err_max_overlap) ? 0.0 : q.err_max_overlap))
                            : letter(q.outcome));
        s += "\n";
    }
    for (const Row& r : rows)
        if (r.method == "reference" && !r.outcome.ok())
            s += fmt::format("  reference failed on {}: {}\n", r.case_name, r.outcome.message);
    return s;
}

std::string drift_text(const std::vector<Drift>& ds) {
    std::string s = "4. Elastic bouncing ball (Hertz, under gravity): energy drift "
                    "(E_end - E_0)/E_0 over N contacts\n";
    s += fmt::format("  {:<12} {:>5} {:>10} {:>10} {:>11} {:>11} {:>8}  {}\n", "method", "a",
                     "asked", "contacts", "drift", "per contact", "wall s", "note");
    for (const Drift& d : ds)
        s += fmt::format("  {:<12} {:>5} {:>10} {:>10} {:>11} {:>11} {:>8}  {}\n", d.method,
                         d.a > 0 ? num(d.a) : "-", d.contacts_asked, d.contacts, num(d.energy_rel),
                         num(d.per_contact), num(d.wall_s),
                         d.status == "ok" ? d.message : d.status + ": " + d.message);
    return s;
}

std::string csv_field(const std::string& s) {
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
}

std::string g(double x) {
    return fmt::format("{:.17g}", x);
}

} // namespace

std::string text(const Study& st, const Options&) {
    std::string s;
    std::vector<Row> rob, sw;
    for (const Row& r : st.rows)
        (r.section == "robustness" ? rob : sw).push_back(r);
    if (!rob.empty()) s += robustness_text(rob) + "\n";
    if (!st.limits.empty()) s += limits_text(st.limits) + "\n";
    if (!sw.empty()) s += sweeps_text(sw) + "\n";
    if (!st.drift.empty()) s += drift_text(st.drift);
    return s;
}

void write(const Study& st, const Options& opt) {
    const FolderLock lock(opt.out_dir, "-o", "stability.json"); // one run's files at a time
    const std::filesystem::path dir(opt.out_dir);
    std::string csv = "section,case,method,a,dt,status,restitution,restitution_ref,"
                      "err_restitution,max_overlap,max_overlap_ref,err_max_overlap,duration,"
                      "duration_ref,err_duration,ref_source,finite,steps,wall_s,message,unstable\n";
    nlohmann::json rows = nlohmann::json::array(), lims = nlohmann::json::array(),
                   drs = nlohmann::json::array();
    auto jn = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    for (const Row& r : st.rows) {
        const Outcome& o = r.outcome;
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                           r.section, csv_field(r.case_name), r.method, g(r.a), g(r.dt), o.status,
                           g(o.restitution), g(r.restitution_ref), g(r.err_restitution),
                           g(o.max_overlap), g(r.max_overlap_ref), g(r.err_max_overlap),
                           g(o.duration), g(r.duration_ref), g(r.err_duration),
                           csv_field(r.ref_source), o.finite ? 1 : 0, o.steps, g(o.wall_s),
                           csv_field(o.message), o.unstable.empty() ? 0 : 1);
        rows.push_back({{"section", r.section},
                        {"case", r.case_name},
                        {"method", r.method},
                        {"a", jn(r.a)},
                        {"dt", jn(r.dt)},
                        {"status", o.status},
                        {"message", o.message},
                        {"restitution", jn(o.restitution)},
                        {"max_overlap", jn(o.max_overlap)},
                        {"duration", jn(o.duration)},
                        {"restitution_ref", jn(r.restitution_ref)},
                        {"max_overlap_ref", jn(r.max_overlap_ref)},
                        {"duration_ref", jn(r.duration_ref)},
                        {"ref_source", r.ref_source},
                        {"err_restitution", jn(r.err_restitution)},
                        {"err_max_overlap", jn(r.err_max_overlap)},
                        {"err_duration", jn(r.err_duration)},
                        {"finite", o.finite},
                        {"steps", o.steps},
                        {"wall_s", jn(o.wall_s)},
                        {"unstable", !o.unstable.empty()}});
        if (!o.unstable.empty()) rows.back()["unstable_reason"] = o.unstable;
    }
    std::string lcsv = "case,method,a_min,omega_dt,theory_omega_dt,stable_rungs_below,failure,"
                       "wall_s\n";
    for (const Limit& l : st.limits) {
        lcsv += fmt::format("{},{},{},{},{},{},{},{}\n", csv_field(l.case_name), l.method,
                            g(l.a_min), g(l.omega_dt), g(l.theory_omega_dt), l.unstable_below,
                            csv_field(l.failure), g(l.wall_s));
        lims.push_back({{"case", l.case_name},
                        {"method", l.method},
                        {"a_min", std::isinf(l.a_min) ? nlohmann::json("inf") : jn(l.a_min)},
                        {"omega_dt", jn(l.omega_dt)},
                        {"theory_omega_dt", std::isinf(l.theory_omega_dt) ? nlohmann::json("inf")
                                                                          : jn(l.theory_omega_dt)},
                        {"stable_rungs_below", l.unstable_below},
                        {"failure_below", l.failure},
                        {"wall_s", l.wall_s}});
    }
    std::string dcsv = "method,a,contacts_asked,contacts,energy_rel,per_contact,wall_s,status,"
                       "message,unstable\n";
    for (const Drift& d : st.drift) {
        dcsv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", d.method, g(d.a), d.contacts_asked,
                            d.contacts, g(d.energy_rel), g(d.per_contact), g(d.wall_s), d.status,
                            csv_field(d.message), d.unstable.empty() ? 0 : 1);
        drs.push_back({{"method", d.method},
                       {"a", jn(d.a)},
                       {"contacts_asked", d.contacts_asked},
                       {"contacts", d.contacts},
                       {"energy_rel", jn(d.energy_rel)},
                       {"per_contact", jn(d.per_contact)},
                       {"wall_s", d.wall_s},
                       {"status", d.status},
                       {"message", d.message},
                       {"unstable", !d.unstable.empty()}});
    }
    nlohmann::json j = {{"criterion",
                         {{"energy_tol", opt.limits.energy_tol},
                          {"a_range", {opt.limits.a_lo, opt.limits.a_hi}},
                          {"bisections", opt.limits.bisections}}},
                        {"sweep_a", opt.sweep_a},
                        {"rows", rows},
                        {"limits", lims},
                        {"drift", drs}};
    write_file_atomic((dir / "stability.csv").string(), csv);
    write_file_atomic((dir / "stability_limits.csv").string(), lcsv);
    write_file_atomic((dir / "stability_drift.csv").string(), dcsv);
    write_file_atomic((dir / "stability.json").string(), j.dump(2) + "\n");
    write_file_atomic((dir / "stability.txt").string(), text(st, opt));
}

Study run(const Options& opt) {
    Study s;
    if (opt.run_robustness) s.rows = robustness(opt);
    if (opt.run_limits) s.limits = limits(opt);
    if (opt.run_sweeps) {
        auto sw = sweeps(opt);
        s.rows.insert(s.rows.end(), sw.begin(), sw.end());
    }
    if (opt.run_drift) s.drift = drift(opt);
    return s;
}

} // namespace demlab::studies::stability
