// Many-body scores written out (many_score_output.hpp).
#include "studies/many_score_output.hpp"

#include "common/output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iterator>

namespace demlab::studies {
namespace {

nlohmann::json spread(double max, double median) {
    return {{"max", json_number(max)}, {"median", json_number(median)}};
}

nlohmann::json numbers(const Quantiles& q) {
    nlohmann::json j = nlohmann::json::array();
    for (double v : q)
        j.push_back(json_number(v));
    return j;
}

nlohmann::json distribution(const Quantiles& run, const Quantiles& ref, double rel) {
    return {{"levels", quantile_levels},
            {"run", numbers(run)},
            {"reference", numbers(ref)},
            {"max_rel", json_number(rel)}};
}

plot::Series named(const std::string& name) {
    plot::Series s;
    s.name = name;
    return s;
}

} // namespace

nlohmann::json many_errors_json(const ManyErrors& e) {
    nlohmann::json j = errors_json(e.summary);
    j["against_time"] = {{"file", "error.csv"},
                         {"common_samples", e.series.size()},
                         {"reference_samples", e.reference_samples},
                         {"overlap_scale", json_number(e.overlap_scale)},
                         {"overlap_scale_source", e.overlap_scale_source},
                         {"time_to_overlap_scale", json_number(e.time_to_overlap_scale)},
                         {"growth_rate", json_number(e.growth_rate)},
                         {"growth_fit",
                          {{"from", json_number(e.growth_from)},
                           {"to", json_number(e.growth_to)},
                           {"points", e.growth_points},
                           {"of", "ln(max_position) against t, least squares"}}}};
    const EpisodeErrors& x = e.episodes;
    j["episodes"] = {{"matched", e.match.pairs.size()},
                     {"matched_by", "pair, and contact intervals that overlap in time"},
                     {"unmatched_run", e.match.unmatched_run},
                     {"unmatched_reference", e.match.unmatched_reference},
                     {"open_run", e.match.open_run},
                     {"open_reference", e.match.open_reference},
                     {"onset_s", spread(x.onset_max, x.onset_median)},
                     {"duration_rel", spread(x.duration_max, x.duration_median)},
                     {"max_overlap_rel", spread(x.overlap_max, x.overlap_median)},
                     {"restitution_rel", spread(x.restitution_max, x.restitution_median)}};
    j["observables"] = {
        {"energy_scale", json_number(e.energy_scale)},
        {"kinetic_rel", json_number(e.kinetic_rel)},
        {"dissipated_rel", json_number(e.dissipated_rel)},
        {"coordination",
         {{"run", json_number(e.coordination_run)},
          {"reference", json_number(e.coordination_ref)},
          {"rel", json_number(e.coordination_rel)},
          {"of", "2 x open contacts (pairs and body-wall) / bodies, mean over common times"}}},
        {"restitution_quantiles",
         distribution(e.restitution_run, e.restitution_ref, e.restitution_quantiles_rel)},
        {"max_overlap_quantiles",
         distribution(e.overlap_run, e.overlap_ref, e.overlap_quantiles_rel)}};
    return j;
}

std::string many_error_csv(const ManyErrors& e) {
    std::string s = "t,max_position,rms_position,kinetic_run,kinetic_reference,dissipated_run,"
                    "dissipated_reference,coordination_run,coordination_reference\n";
    auto num = [](double x) { return std::isfinite(x) ? fmt::format("{}", x) : std::string(); };
    for (const TimeError& t : e.series)
        fmt::format_to(std::back_inserter(s), "{},{},{},{},{},{},{},{},{}\n", t.t, t.max_position,
                       t.rms_position, num(t.kinetic_run), num(t.kinetic_ref),
                       num(t.dissipated_run), num(t.dissipated_ref), num(t.coordination_run),
                       num(t.coordination_ref));
    return s;
}

std::string plot_many_errors(const ManyErrors& e, const std::string& dir,
                             const std::string& title) {
    plot::Figure f;
    f.title = title + ": position error against the reference";
    f.xlabel = "t (s)";
    f.ylabel = "position error (m)";
    f.logy = true;
    plot::Series mx = named("max over bodies"), rms = named("RMS over bodies"),
                 scale = named("overlap scale");
    scale.style = "lines";
    for (const TimeError& t : e.series) {
        mx.x.push_back(t.t), mx.y.push_back(t.max_position);
        rms.x.push_back(t.t), rms.y.push_back(t.rms_position);
        scale.x.push_back(t.t), scale.y.push_back(e.overlap_scale);
    }
    f.series = {mx, rms, scale};
    const auto path = [&](const char* name) {
        return (std::filesystem::path(dir) / name).string();
    };
    const plot::Rendered a = plot::render(f, path("error.png"));

    plot::Figure g;
    g.title = title + ": observables, run against reference";
    g.xlabel = "t (s)";
    g.ylabel = "energy / reference's largest kinetic energy; coordination number";
    plot::Series kr = named("kinetic, run"), kf = named("kinetic, reference"),
                 dr = named("dissipated, run"), df = named("dissipated, reference"),
                 zr = named("coordination, run"), zf = named("coordination, reference");
    const double s = e.energy_scale > 0 ? e.energy_scale : 1.0;
    for (const TimeError& t : e.series) {
        for (auto [ser, v] : {std::pair{&kr, t.kinetic_run / s},
                              {&kf, t.kinetic_ref / s},
                              {&dr, t.dissipated_run / s},
                              {&df, t.dissipated_ref / s},
                              {&zr, t.coordination_run},
                              {&zf, t.coordination_ref}}) {
            ser->x.push_back(t.t);
            ser->y.push_back(v);
        }
    }
    g.series = {kr, kf, dr, df, zr, zf};
    const plot::Rendered b = plot::render(g, path("observables.png"));
    return a.drawn && b.drawn ? std::string() : (a.drawn ? b.message : a.message);
}

} // namespace demlab::studies
