// The figures of `demlab study danby` (Danby Figs. 3-8), all through
// common/plot.hpp, and write_outputs (danby_output.hpp).
#include "common/errors.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/plot.hpp"
#include "studies/danby_output.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

namespace demlab::studies::danby {
namespace {

using Select = std::function<bool(const Point&)>;

std::string case_label(const Case& c) {
    if (c.collision.damped() && c.collision.beta != 0.5)
        return fmt::format("damped (beta = {}), e = {}", c.collision.beta, c.collision.target_e);
    return c.collision.damped() ? fmt::format("damped, e = {}", c.collision.target_e)
                                : fmt::format("elastic, alpha = {}", c.collision.alpha);
}

// The methods of r in first-appearance order, optionally of one nominal order.
std::vector<std::string> methods_of(const SweepResult& r, int order = 0) {
    std::vector<std::string> m;
    for (const Point& p : r.points)
        if ((order == 0 || p.nominal_order == order) &&
            std::find(m.begin(), m.end(), p.method) == m.end())
            m.push_back(p.method);
    return m;
}

std::vector<double> nfms_of(const SweepResult& r) {
    std::set<double> s;
    for (const Point& p : r.points)
        s.insert(p.nfm);
    return {s.begin(), s.end()};
}

std::vector<int> orders_of(const SweepResult& r) {
    std::set<int> s;
    for (const Point& p : r.points)
        s.insert(p.nominal_order);
    return {s.begin(), s.end()};
}

// One series per method: x(point) against |eps| over the selected points.
void add_series(plot::Figure& f, const SweepResult& r, const std::vector<std::string>& methods,
                const Select& sel, double (*x)(const Point&, const SweepResult&),
                const std::string& suffix = "") {
    for (const auto& m : methods) {
        plot::Series s;
        s.name = m + suffix;
        for (const Point& p : r.points)
            if (p.method == m && sel(p) && p.ok()) {
                s.x.push_back(x(p, r));
                s.y.push_back(std::abs(p.epsilon));
            }
        f.series.push_back(std::move(s));
    }
}

double x_dtstar(const Point& p, const SweepResult&) {
    return 1 / p.a;
}
double x_nfm(const Point& p, const SweepResult&) {
    return p.nfm;
}
double x_e(const Point& p, const SweepResult& r) {
    return r.cases[p.case_index].collision.target_e;
}

// A guide line of slope `order` through the geometric middle of the data.
void add_slope(plot::Figure& f, int order) {
    std::vector<double> xs, ys;
    for (const auto& s : f.series)
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (s.y[i] > 0) {
                xs.push_back(std::log10(s.x[i]));
                ys.push_back(std::log10(s.y[i]));
            }
    if (xs.size() < 2) return;
    const auto [xlo, xhi] = std::minmax_element(xs.begin(), xs.end());
    double my = 0;
    for (double y : ys)
        my += y;
    my /= static_cast<double>(ys.size());
    const double mx = 0.5 * (*xlo + *xhi);
    plot::Series g;
    g.name = fmt::format("slope {}", order);
    g.style = "lines dashtype 2 lc rgb 'gray'";
    for (double x : {*xlo, *xhi}) {
        g.x.push_back(std::pow(10.0, x));
        g.y.push_back(std::pow(10.0, my + order * (x - mx)));
    }
    f.series.push_back(std::move(g));
}

const char* eps_label = "|epsilon| = |x_max,num - x_max,exact| / delta_max";

} // namespace

std::vector<std::string> write_outputs(const SweepResult& r, const std::string& dir) {
    const FolderLock lock(dir, "-o", "fits.json"); // one run's files at a time
    std::vector<std::string> messages;
    auto draw = [&](const plot::Figure& f, const std::string& name) {
        messages.push_back(plot::render(f, (std::filesystem::path(dir) / name).string()).message);
    };
    const std::string sw = to_string(r.sweep);

    for (std::size_t c = 0; c < r.cases.size(); ++c) {
        const Case& cs = r.cases[c];
        const int ci = static_cast<int>(c);
        const std::string tag =
            cs.collision.damped() ? "damped" : fmt::format("elastic_alpha{}", cs.collision.alpha);
        if (r.sweep == Sweep::dt || r.sweep == Sweep::alpha) {
            for (double nfm : nfms_of(r))
                for (int order : orders_of(r)) {
                    plot::Figure f;
                    f.title = fmt::format("Danby {} sweep: order-{} schemes, {}, N_FM = {}", sw,
                                          order, case_label(cs), nfm);
                    f.xlabel = "dt* = dt / t_c";
                    f.ylabel = eps_label;
                    f.logx = f.logy = true;
                    add_series(
                        f, r, methods_of(r, order),
                        [&](const Point& p) { return p.case_index == ci && p.nfm == nfm; },
                        x_dtstar);
                    add_slope(f, order);
                    draw(f, fmt::format("eps_vs_dt_{}_nfm{}_order{}.png", tag, nfm, order));
                }
        }
        if (r.sweep == Sweep::nfm)
            for (int order : orders_of(r)) {
                plot::Figure f;
                f.title = fmt::format("Danby N_FM sweep (dt* = 3e-3): order-{} schemes, {}", order,
                                      case_label(cs));
                f.xlabel = "N_FM = (t_i - t_nearest) / dt";
                f.ylabel = eps_label;
                f.logy = true;
                add_series(
                    f, r, methods_of(r, order), [&](const Point& p) { return p.case_index == ci; },
                    x_nfm);
                draw(f, fmt::format("eps_vs_nfm_{}_order{}.png", tag, order));
            }
    }
    if (r.sweep == Sweep::restitution)
        for (double nfm : nfms_of(r))
            for (int order : orders_of(r)) {
                plot::Figure f;
                f.title =
                    fmt::format("Danby restitution sweep (dt* = 3e-3): order-{} schemes, N_FM = {}",
                                order, nfm);
                f.xlabel = "coefficient of restitution e";
                f.ylabel = eps_label;
                f.logy = true;
                add_series(
                    f, r, methods_of(r, order), [&](const Point& p) { return p.nfm == nfm; }, x_e);
                draw(f, fmt::format("eps_vs_e_nfm{}_order{}.png", nfm, order));
            }

    write_file_atomic((std::filesystem::path(dir) / "points.csv").string(), points_csv(r));
    write_file_atomic((std::filesystem::path(dir) / "fits.json").string(),
                      fits_json(r).dump(2) + "\n");
    return messages;
}

} // namespace demlab::studies::danby
