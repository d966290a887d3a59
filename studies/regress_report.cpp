// Reports of a regression check: a table for people, JUnit XML and JSON
// for CI systems.
#include "studies/regress_run.hpp"

#include "common/output.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace demlab::studies::regress {
namespace {

std::string fig(double x, const std::string& unit) {
    if (!std::isfinite(x)) return "-";
    if (unit == "count") return fmt::format("{:.0f}", x);
    return fmt::format("{:.4e}", x);
}

std::string band(const FigureCheck& f) {
    if (!std::isfinite(f.old_value)) return "-";
    return fmt::format("[{}, {}]", fig(f.band.lo, f.unit), fig(f.band.hi, f.unit));
}

// How far a figure moved, in half-widths of its band (>1: outside).
double moved(const FigureCheck& f) {
    const double w = 0.5 * (f.band.hi - f.band.lo);
    const double d = std::abs(f.new_value - f.old_value);
    if (!std::isfinite(d))
        return std::isfinite(f.old_value) != std::isfinite(f.new_value) ? 1e300 : 0;
    return w > 0 ? d / w : (d > 0 ? 1e300 : 0);
}

std::string label(const CaseResult& r) {
    return std::filesystem::path(r.file).filename().string();
}

std::string status_word(Status s) {
    return s == Status::regressed ? "REGRESSED" : to_string(s);
}

std::string xml(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
        case '&':
            o += "&amp;";
            break;
        case '<':
            o += "&lt;";
            break;
        case '>':
            o += "&gt;";
            break;
        case '"':
            o += "&quot;";
            break;
        case '\'':
            o += "&apos;";
            break;
        default:
            o += c;
        }
    }
    return o;
}

std::string figure_line(const FigureCheck& f) {
    return fmt::format("{} {}: old {}, new {}, band {}{}", to_string(f.status), f.name,
                       fig(f.old_value, f.unit), fig(f.new_value, f.unit), band(f),
                       f.note.empty() ? "" : " (" + f.note + ")");
}

} // namespace

Tally tally(const std::vector<CaseResult>& results) {
    Tally t;
    for (const auto& r : results) {
        switch (r.status) {
        case Status::ok:
            ++t.ok;
            break;
        case Status::improved:
            ++t.improved;
            break;
        case Status::regressed:
            ++t.regressed;
            break;
        case Status::stale:
            ++t.stale;
            break;
        }
    }
    return t;
}

std::string table_text(const std::vector<CaseResult>& results, bool verbose) {
    std::size_t wc = 4;
    for (const auto& r : results)
        wc = std::max(wc, label(r).size());
    const std::string head = fmt::format("{:<9}  {:<{}}  {:<22} {:>11} {:>11}  {}\n", "status",
                                         "case", wc, "figure", "old", "new", "band");
    std::string s = head;
    auto row = [&](const std::string& st, const std::string& c, const FigureCheck& f) {
        s += fmt::format("{:<9}  {:<{}}  {:<22} {:>11} {:>11}  {}{}\n", st, c, wc, f.name,
                         fig(f.old_value, f.unit), fig(f.new_value, f.unit), band(f),
                         f.note.empty() ? "" : "  " + f.note);
    };
    for (const auto& r : results) {
        const std::string st = status_word(r.status);
        std::vector<const FigureCheck*> shown;
        for (const auto& f : r.figures)
            if (verbose || f.status != Status::ok) shown.push_back(&f);
        std::stable_sort(shown.begin(), shown.end(), [](auto* a, auto* b) {
            return (a->status == Status::regressed) > (b->status == Status::regressed);
        });
        if (shown.empty() && !r.figures.empty()) {
            // every figure in its band: show the one that moved most
            auto most = std::max_element(r.figures.begin(), r.figures.end(),
                                         [](auto& a, auto& b) { return moved(a) < moved(b); });
            shown.push_back(&*most);
        }
        const std::size_t limit = verbose ? shown.size() : 8;
        for (std::size_t k = 0; k < std::min(limit, shown.size()); ++k)
            row(k == 0 ? st : "", k == 0 ? label(r) : "", *shown[k]);
        if (shown.size() > limit)
            s +=
                fmt::format("{:<9}  {:<{}}  ... {} more figure(s) outside their band (--verbose)\n",
                            "", "", wc, shown.size() - limit);
        if (shown.empty()) s += fmt::format("{:<9}  {:<{}}\n", st, label(r), wc);
        for (const auto& n : r.notes)
            s += fmt::format("{:<9}  {:<{}}  {}\n", "", "", wc, n);
    }
    const Tally t = tally(results);
    s += fmt::format("{} case(s): {} ok, {} improved, {} regressed, {} stale\n", results.size(),
                     t.ok, t.improved, t.regressed, t.stale);
    return s;
}

std::string junit_xml(const std::vector<CaseResult>& results) {
    const Tally t = tally(results);
    double total = 0;
    for (const auto& r : results)
        total += r.wall_s;
    std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += fmt::format("<testsuites name=\"demlab regress\" tests=\"{}\" failures=\"{}\" "
                     "skipped=\"{}\" time=\"{:.3f}\">\n",
                     results.size(), t.regressed, t.stale, total);
    s += fmt::format("  <testsuite name=\"demlab regress\" tests=\"{}\" failures=\"{}\" "
                     "errors=\"0\" skipped=\"{}\" time=\"{:.3f}\">\n",
                     results.size(), t.regressed, t.stale, total);
    for (const auto& r : results) {
        s += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3f}\"",
                         xml(r.scene_id), xml(label(r)), r.wall_s);
        std::string body;
        for (const auto& f : r.figures)
            if (f.status != Status::ok) body += figure_line(f) + "\n";
        for (const auto& n : r.notes)
            body += n + "\n";
        if (r.status == Status::regressed) {
            std::size_t bad = 0;
            for (const auto& f : r.figures)
                bad += f.status == Status::regressed;
            s += fmt::format(">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n",
                             xml(fmt::format("{} figure(s) outside their band", bad)), xml(body));
        } else if (r.status == Status::stale) {
            s += fmt::format(">\n      <skipped message=\"{}\"/>\n    </testcase>\n",
                             xml("stale: " + (r.notes.empty() ? std::string() : r.notes[0])));
        } else if (!body.empty()) {
            s += fmt::format(">\n      <system-out>{}</system-out>\n    </testcase>\n", xml(body));
        } else {
            s += "/>\n";
        }
    }
    s += "  </testsuite>\n</testsuites>\n";
    return s;
}

std::string report_json(const std::vector<CaseResult>& results) {
    nlohmann::ordered_json j;
    const Tally t = tally(results);
    j["summary"] = {{"cases", results.size()},
                    {"ok", t.ok},
                    {"improved", t.improved},
                    {"regressed", t.regressed},
                    {"stale", t.stale}};
    auto& cases = j["cases"] = nlohmann::ordered_json::array();
    for (const auto& r : results) {
        nlohmann::ordered_json c = {
            {"file", r.file},  {"scene", r.scene_id},           {"method", r.method},
            {"dt", r.dt},      {"status", to_string(r.status)}, {"wall_s", r.wall_s},
            {"notes", r.notes}};
        auto& figs = c["figures"] = nlohmann::ordered_json::array();
        for (const auto& f : r.figures) {
            nlohmann::ordered_json fj = {{"name", f.name},
                                         {"unit", f.unit},
                                         {"old", json_number(f.old_value)},
                                         {"band", {json_number(f.band.lo), json_number(f.band.hi)}},
                                         {"new", json_number(f.new_value)},
                                         {"status", to_string(f.status)}};
            if (!f.note.empty()) fj["note"] = f.note;
            figs.push_back(std::move(fj));
        }
        cases.push_back(std::move(c));
    }
    return j.dump(2) + "\n";
}

} // namespace demlab::studies::regress
