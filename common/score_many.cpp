// Scoring a many-body run against its reference (score_many.hpp).
#include "common/score_many.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab {

Quantiles quantiles(std::vector<double> x) {
    x.erase(std::remove_if(x.begin(), x.end(), [](double v) { return !std::isfinite(v); }),
            x.end());
    Quantiles q;
    q.fill(nan);
    if (x.empty()) return q;
    std::sort(x.begin(), x.end());
    for (std::size_t k = 0; k < quantile_levels.size(); ++k) {
        const double h = quantile_levels[k] * static_cast<double>(x.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(h));
        const std::size_t hi = std::min(lo + 1, x.size() - 1);
        q[k] = x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
    }
    return q;
}

bool same_time(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

namespace {

double rel(double a, double b) {
    return b != 0 ? std::abs(a - b) / std::abs(b) : std::abs(a - b);
}

double median(std::vector<double> x) {
    x.erase(std::remove_if(x.begin(), x.end(), [](double v) { return !std::isfinite(v); }),
            x.end());
    if (x.empty()) return nan;
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

double max_of(const std::vector<double>& x) {
    double m = nan;
    for (double v : x)
        if (std::isfinite(v)) m = std::isnan(m) ? v : std::max(m, v);
    return m;
}

// Index pairs (a, b) of the times the two sorted lists share.
std::vector<std::pair<std::size_t, std::size_t>> common(const std::vector<double>& a,
                                                        const std::vector<double>& b) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (same_time(a[i], b[j]))
            out.emplace_back(i++, j++);
        else if (a[i] < b[j])
            ++i;
        else
            ++j;
    }
    return out;
}

// Position difference, minimum image on the periodic axes.
Vec3 difference(const Scene& scene, Vec3 d) {
    if (!scene.box) return d;
    for (int k = 0; k < 3; ++k)
        if (scene.box->periodic[static_cast<std::size_t>(k)]) {
            const double L = scene.box->max[k] - scene.box->min[k];
            d[k] -= L * std::round(d[k] / L);
        }
    return d;
}

void positions(const Scene& scene, const Trajectory& a, const Trajectory& b, ManyErrors& e) {
    const std::size_t n = std::min(a.bodies(), b.bodies());
    double sum2 = 0;
    std::size_t count = 0;
    for (const auto& [i, j] : common(a.t, b.t)) {
        TimeError te;
        te.t = b.t[j];
        double s2 = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const double d = difference(scene, a.pos(i, k) - b.pos(j, k)).norm();
            te.max_position = std::max(te.max_position, d);
            s2 += d * d;
        }
        te.rms_position = n ? std::sqrt(s2 / static_cast<double>(n)) : 0.0;
        sum2 += s2, count += n;
        e.series.push_back(te);
    }
    e.reference_samples = static_cast<int>(b.t.size());
    if (e.series.empty()) return;
    e.summary.max_position = 0;
    for (const TimeError& te : e.series)
        e.summary.max_position = std::max(e.summary.max_position, te.max_position);
    e.summary.rms_position = count ? std::sqrt(sum2 / static_cast<double>(count)) : 0.0;
    e.summary.final_position = e.series.back().max_position;
}

void energies(const Scene& scene, const ManySeries& a, const ManySeries& b, ManyErrors& e) {
    const double n = static_cast<double>(std::max<std::size_t>(scene.bodies.size(), 1));
    e.energy_scale = max_of(b.kinetic);
    double zr = 0, zf = 0;
    int m = 0;
    auto it = e.series.begin(); // both by time: one sweep
    for (const auto& [i, j] : common(a.t, b.t)) {
        while (it != e.series.end() && it->t < b.t[j] && !same_time(it->t, b.t[j]))
            ++it;
        if (it == e.series.end()) break;
        if (!same_time(it->t, b.t[j])) continue;
        it->kinetic_run = a.kinetic[i], it->kinetic_ref = b.kinetic[j];
        it->dissipated_run = a.dissipated[i], it->dissipated_ref = b.dissipated[j];
        it->coordination_run = 2 * a.contacts[i] / n, it->coordination_ref = 2 * b.contacts[j] / n;
        zr += it->coordination_run, zf += it->coordination_ref, ++m;
        if (e.energy_scale > 0) {
            const double dk = std::abs(a.kinetic[i] - b.kinetic[j]) / e.energy_scale;
            const double dd = std::abs(a.dissipated[i] - b.dissipated[j]) / e.energy_scale;
            e.kinetic_rel = std::isnan(e.kinetic_rel) ? dk : std::max(e.kinetic_rel, dk);
            e.dissipated_rel = std::isnan(e.dissipated_rel) ? dd : std::max(e.dissipated_rel, dd);
        }
    }
    if (m == 0) return;
    e.coordination_run = zr / m, e.coordination_ref = zf / m;
    e.coordination_rel = rel(e.coordination_run, e.coordination_ref);
}

void growth(const Scene& scene, const std::vector<Episode>& ref, ManyErrors& e) {
    double rmin = std::numeric_limits<double>::infinity();
    for (const Body& b : scene.bodies)
        rmin = std::min(rmin, b.radius);
    std::vector<double> xmax;
    for (const Episode& ep : ref)
        if (std::isfinite(ep.separation)) xmax.push_back(ep.max_overlap);
    e.overlap_scale = median(xmax);
    e.overlap_scale_source = "the reference's median maximum overlap";
    if (!(e.overlap_scale > 0)) {
        e.overlap_scale = 1e-2 * rmin;
        e.overlap_scale_source = "1e-2 x the smallest radius (the reference has no episode)";
    }
    const auto& s = e.series;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k].max_position < e.overlap_scale) continue;
        const double prev = k > 0 ? s[k - 1].max_position : 0;
        e.time_to_overlap_scale = prev > 0 ? s[k - 1].t + (s[k].t - s[k - 1].t) *
                                                              std::log(e.overlap_scale / prev) /
                                                              std::log(s[k].max_position / prev)
                                           : s[k].t;
        break;
    }
    // fit range: first error above the floor .. first reaching rmin, or the maximum
    const double floor = growth_floor_factor * rmin;
    std::size_t from = s.size(), to = 0, peak = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k].max_position > s[peak].max_position) peak = k;
        if (from == s.size() && s[k].max_position > floor) from = k;
    }
    if (from == s.size()) return;
    to = peak;
    for (std::size_t k = from; k < s.size(); ++k)
        if (s[k].max_position >= rmin) {
            to = std::min(to, k);
            break;
        }
    if (to <= from) return;
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double m = static_cast<double>(to - from + 1);
    for (std::size_t k = from; k <= to; ++k) {
        const double t = s[k].t, y = std::log(s[k].max_position);
        st += t, sy += y, stt += t * t, sty += t * y;
    }
    const double den = m * stt - st * st;
    if (!(den > 0)) return;
    e.growth_rate = (m * sty - st * sy) / den;
    e.growth_from = s[from].t, e.growth_to = s[to].t;
    e.growth_points = static_cast<int>(m);
}

void episodes(const Result& run, const Result& ref, ManyErrors& e) {
    e.match = match_episodes(run.episodes, ref.episodes);
    std::vector<double> onset, duration, overlap, rest;
    for (const auto& [i, j] : e.match.pairs) {
        const Episode& a = run.episodes[i];
        const Episode& r = ref.episodes[j];
        onset.push_back(std::abs(a.onset - r.onset));
        duration.push_back(rel(a.duration(), r.duration()));
        overlap.push_back(rel(a.max_overlap, r.max_overlap));
        if (std::isfinite(a.restitution) && std::isfinite(r.restitution))
            rest.push_back(rel(a.restitution, r.restitution));
    }
    EpisodeErrors& x = e.episodes;
    x.onset_max = max_of(onset), x.onset_median = median(onset);
    x.duration_max = max_of(duration), x.duration_median = median(duration);
    x.overlap_max = max_of(overlap), x.overlap_median = median(overlap);
    x.restitution_max = max_of(rest), x.restitution_median = median(rest);
    Errors& s = e.summary;
    s.episodes_run = static_cast<int>(run.episodes.size()) - e.match.open_run;
    s.episodes_reference = static_cast<int>(ref.episodes.size()) - e.match.open_reference;
    s.episodes_matched = static_cast<int>(e.match.pairs.size());
    s.max_overlap_rel = x.overlap_max, s.duration_rel = x.duration_max;
    s.restitution_rel = x.restitution_max;
}

std::vector<double> field(const std::vector<Episode>& eps, double Episode::*f) {
    std::vector<double> v;
    for (const Episode& ep : eps)
        if (std::isfinite(ep.separation)) v.push_back(ep.*f);
    return v;
}

double quantiles_rel(const Quantiles& a, const Quantiles& b) {
    double m = nan;
    for (std::size_t k = 0; k < a.size(); ++k) {
        const double r = rel(a[k], b[k]);
        if (std::isfinite(r)) m = std::isnan(m) ? r : std::max(m, r);
    }
    return m;
}

} // namespace

ManyErrors score_many(const Scene& scene, const ManyRecord& run, const ManyRecord& ref) {
    ManyErrors e;
    positions(scene, run.result.trajectory, ref.result.trajectory, e);
    energies(scene, run.energy, ref.energy, e);
    growth(scene, ref.result.episodes, e);
    episodes(run.result, ref.result, e);
    e.restitution_run = quantiles(field(run.result.episodes, &Episode::restitution));
    e.restitution_ref = quantiles(field(ref.result.episodes, &Episode::restitution));
    e.overlap_run = quantiles(field(run.result.episodes, &Episode::max_overlap));
    e.overlap_ref = quantiles(field(ref.result.episodes, &Episode::max_overlap));
    e.restitution_quantiles_rel = quantiles_rel(e.restitution_run, e.restitution_ref);
    e.overlap_quantiles_rel = quantiles_rel(e.overlap_run, e.overlap_ref);
    return e;
}

} // namespace demlab
