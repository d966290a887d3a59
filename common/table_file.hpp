// Tables of the Zhang & Whiten (1998) method: the normalised single-contact
// solution ("curve", their section 4) and the one-step "new motion table"
// (their section 5), as plain data, and their file format. Both halves read
// them: reference/ builds (reference/table_builder.hpp), dem/ steps with
// them (dem/table_*.hpp). The derivations are in docs/table-method.md.
//
// Every supported law normalises to one equation per law and parameters,
// free of the impact speed v0 (x = L x*, t = (L/v0) t*, v = v0 v*):
//     x*'' + lambda x*^beta x*'^gamma + x*^alpha = 0,  x*(0) = 0, x*'(0) = 1
// with L = (m v0^2 / k)^(1/(alpha+1)). The phase variable
//     z = v / sqrt(v^2 + (k/m) x^(alpha+1)) = v* / sqrt(v*^2 + x*^(alpha+1))
// (their eq. 19 with the law's elastic exponent) does not depend on v0.
#pragma once
#include "common/laws.hpp"

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace demlab::table {

/// The file format version this build writes. Files of version
/// oldest_read_version .. format_version are read; older ones are refused
/// with the command that rebuilds them.
/// 2: the data checksum is FNV-1a 64 with its published offset basis
///    (version 1 used a wrong one, 1469598103934665603).
/// 3: optional header key "family": the curves of a law whose normalised
///    damping depends on the impact speed, one per lambda node (a version 2
///    file is a version 3 file without it).
inline constexpr int format_version = 3;
inline constexpr int oldest_read_version = 2;
/// The generation of the tables' content that cache keys name: it changes
/// when what a table holds for a given law changes, not when the format
/// gains a key that older files lack (a version 2 table is still valid).
inline constexpr int cache_generation = 2;
/// What changed since the previous version, for the refusal message.
inline constexpr std::string_view old_format_note =
    "version 1's data checksum used a wrong FNV-1a offset basis";
/// The 8 bytes every table file starts with.
inline constexpr std::string_view file_magic = "DEMLABTB";

/// The speed-free normalised contact equation (see the file comment).
struct NormalForm {
    double alpha = 1.5; // elastic exponent
    double beta = 0;    // overlap exponent of the damping term
    double gamma = 1;   // rate exponent of the damping term
    double lambda = 0;  // normalised damping coefficient (0: elastic)
    EndRule end = EndRule::overlap;

    /// Normalised force (the contact's force / (m L / T^2)).
    double force(double x, double v) const {
        const double f = spow(x, alpha);
        return lambda == 0 ? f : f + lambda * spow(x, beta) * spow(v, gamma);
    }
    /// Phase angle atan2(x^((alpha+1)/2), v): 0 at onset, pi/2 at maximum
    /// overlap, pi at separation with x = 0. z = cos(phase); the angle is
    /// what lookups use, because it keeps full precision where z is near +-1.
    double phase(double x, double v) const {
        return std::atan2(std::pow(std::max(x, 0.0), 0.5 * (alpha + 1)), v);
    }
    double z(double x, double v) const { return std::cos(phase(x, v)); }
};

/// A law's normal form together with its dimensional scale k/m. For a law
/// whose normalised damping keeps the impact speed v0 (kuwabara-kono;
/// general unless its exponents cancel the speed), lambda = lambda_1 v0^e:
/// `exponent` is e and form.lambda is lambda_1, its value at v0 = 1 m/s.
struct Normalisation {
    NormalForm form;
    double k_over_m = 0; // k / m_eff
    double exponent = 0; // e; 0: speed-free (form.lambda serves every impact)

    bool speed_free() const { return exponent == 0; }
    /// The normalised damping of an impact at v0 (form.lambda when speed-free).
    double lambda_at(double v0) const {
        return exponent == 0 ? form.lambda : form.lambda * std::pow(v0, exponent);
    }

    /// L(v0) = (v0^2 m / k)^(1/(alpha+1)) and its inverse.
    double length(double v0) const { return std::pow(v0 * v0 / k_over_m, 1 / (form.alpha + 1)); }
    double speed_from_length(double L) const {
        return std::sqrt(k_over_m * std::pow(L, form.alpha + 1));
    }
    /// The phase angle of a dimensional state (x, v).
    double phase(double x, double v) const {
        return std::atan2(std::sqrt(k_over_m * std::pow(std::max(x, 0.0), form.alpha + 1)), v);
    }
};
/// Throws InputError naming the law when its normal form keeps the impact
/// speed (the callers that need one curve for every impact).
Normalisation normalise(const Law& law, double m_eff);
/// Any law the table methods serve, speed-dependent ones included (served
/// by a CurveFamily). Throws InputError naming the law for what stays
/// refused: a damping exponent e < 0 (lambda grows without bound as the
/// impact speed falls, so no finite family covers slow impacts).
Normalisation normalise_family(const Law& law, double m_eff);

struct Curve;
/// Per sample of a curve, what its lookups read besides t, x, v
/// (dem/table_curve.hpp): the phase angle NormalForm::phase, increasing; its
/// numerator x^((alpha+1)/2) (`lift`: the phase is the angle of the vector
/// (v, lift), which the lookups compare by cross products); and the
/// acceleration -NormalForm::force. Derived from the samples, never stored in
/// the file.
struct CurveSamples {
    std::vector<double> phase, lift, acc;
};
CurveSamples derive_samples(const Curve& c);

/// A curve's CurveSamples, derived on the first use and kept with the curve
/// for every later lookup, of this run and of every run that shares the
/// loaded curve (a family's members that no contact reads are never
/// derived). Thread-safe. A copy of the curve starts without them (it may be
/// changed); the curve must not be changed after its first use, nor used
/// after it was moved from.
class SampleCache {
public:
    SampleCache() : slot_(std::make_unique<Slot>()) {}
    SampleCache(const SampleCache&) : SampleCache() {}
    SampleCache& operator=(const SampleCache&) {
        slot_ = std::make_unique<Slot>();
        return *this;
    }
    SampleCache(SampleCache&&) noexcept = default;
    SampleCache& operator=(SampleCache&&) noexcept = default;
    ~SampleCache() = default;
    const CurveSamples& get(const Curve& c) const {
        if (slot_->ready.load(std::memory_order_acquire)) return slot_->samples;
        return derive(c);
    }

private:
    struct Slot {
        std::atomic<bool> ready{false};
        std::mutex m;
        CurveSamples samples;
    };
    const CurveSamples& derive(const Curve& c) const;
    std::unique_ptr<Slot> slot_;
};

/// The normalised single-contact solution, sampled at t[i] from onset
/// (t = 0, x = 0, v = 1) to the end of the contact (x = 0, or zero force for
/// end rule "force"). Between samples the state is the cubic Hermite
/// interpolant of x (slope v) and of v (slope the acceleration -force).
struct Curve {
    NormalForm form;
    std::vector<double> t, x, v, z;
    bool ended = false; // false: the contact had not ended at t.back() (stopped at t_limit)
    double t_peak = 0, x_peak = 0; // maximum overlap
    double rtol = 0;               // CVODE relative tolerance of the integration
    double interp_error = 0;       // measured max |interpolant - integration| (x and v)
    double build_seconds = 0;
    SampleCache cache; // the derived CurveSamples (see SampleCache)
    double restitution() const { return ended ? -v.back() : std::nan(""); }
    double t_end() const { return t.back(); }
    const CurveSamples& samples() const { return cache.get(*this); }
};

/// The curve's state at time t (normalised): the cubic Hermite interpolant
/// on the sample interval holding t (`seg`: index i with t[i] <= t <= t[i+1],
/// found by binary search when not given); before 0 the free approach
/// x = t, after the end the free continuation x_end + v_end (t - t_end).
struct CurveState {
    double x, v;
};
CurveState curve_state(const Curve& c, double t);
CurveState curve_state(const Curve& c, std::size_t seg, double t);
/// The same with the samples' accelerations given by acc(i) (a lookup that
/// stores them instead of evaluating the law at both ends).
template <class Acc>
CurveState curve_state(const Curve& c, std::size_t i, double t, Acc&& acc) {
    if (t <= 0) return {t, 1.0};
    if (t >= c.t.back()) return {c.x.back() + c.v.back() * (t - c.t.back()), c.v.back()};
    const double h = c.t[i + 1] - c.t[i];
    const double s = (t - c.t[i]) / h;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    const double a0 = acc(i), a1 = acc(i + 1);
    return {h00 * c.x[i] + h * (h10 * c.v[i] + h11 * c.v[i + 1]) + h01 * c.x[i + 1],
            h00 * c.v[i] + h * (h10 * a0 + h11 * a1) + h01 * c.v[i + 1]};
}
/// Index i of the sample interval [t[i], t[i+1]] holding t (clamped).
std::size_t curve_segment(const Curve& c, double t);

/// The curves of a speed-dependent law (Normalisation::exponent != 0), one
/// per node of a lambda grid uniform on [0, lambda(v_max)]: curves[j] has
/// lambda_j = j lambda(v_max) / (n - 1) (curve 0: the elastic curve). A
/// contact's impact speed v0 fixes its lambda; its step is the Catmull-Rom
/// combination (table::stencil) of the steps on the 4 curves around it.
/// Uniform in lambda rather than in log lambda because lambda -> 0 as v0 ->
/// 0 (slow and resting contacts), which a log grid cannot reach, and the
/// curves are smooth in lambda down to 0 (docs/table-method.md section 8).
struct CurveFamily {
    double exponent = 0;    // lambda = lambda_unit v0^exponent, exponent > 0
    double lambda_unit = 0; // lambda at v0 = 1 m/s
    double v_max = 0;       // largest impact speed covered, m/s
    std::vector<Curve> curves;

    bool empty() const { return curves.empty(); }
    double lambda_max() const { return lambda_unit * std::pow(v_max, exponent); }
    /// lambda(v0) in node units of the grid (curves.size() - 1 at v_max).
    double node_of(double v0) const {
        return lambda_unit * std::pow(v0, exponent) / lambda_max() *
               static_cast<double>(curves.size() - 1);
    }
};

/// A uniform axis lo, lo + step, ..., lo + (n-1) step.
struct Axis {
    double lo = 0, step = 0;
    int n = 0;
    double at(int i) const { return lo + i * step; }
    double hi() const { return lo + (n - 1) * step; }
};

/// Values on an x-by-v grid, stored row by row: value(ix, iv) = f[iv * x.n + ix].
/// The x axis is uniform in u = (x / x_scale)^(1 / x_power), u in [0, 1]:
/// near x = 0 the entries behave like x^(alpha+1) and x^(beta+1) (the
/// force integrated over the part of the step in contact), which are
/// integer powers of u for the right x_power (4 for tsuji, 2 for hertz, 1
/// for linear), so the interpolation keeps its order there.
/// The onset grid's rate axis is likewise uniform in w = (v / v_scale)^(1 / v_power)
/// (entries ~ v^(alpha+1)... as v -> 0); the contact grid's is plain v.
struct Grid {
    Axis x, v; // x: the u axis; v: the w axis
    double x_scale = 1, x_power = 1;
    double v_scale = 1, v_power = 1;
    std::vector<double> dv, dx;
    std::size_t index(int ix, int iv) const { return static_cast<std::size_t>(iv) * x.n + ix; }
    double u_of(double x) const {
        const double r = x / x_scale;
        if (x_power == 1) return r;
        if (x_power == 2) return std::sqrt(r);
        if (x_power == 4) return std::sqrt(std::sqrt(r));
        return std::pow(r, 1 / x_power);
    }
    double x_of(double u) const { return x_scale * std::pow(u, x_power); }
    double w_of(double v) const {
        if (v_power == 1) return v;
        const double r = v / v_scale;
        if (v_power == 2) return std::sqrt(r);
        if (v_power == 4) return std::sqrt(std::sqrt(r));
        return std::pow(r, 1 / v_power);
    }
    double v_of(double w) const { return v_power == 1 ? w : v_scale * std::pow(w, v_power); }
};

/// The x_power that makes x^(alpha+1) and x^(beta+1) integer powers of u
/// (the smallest d <= 8 that does; 4 when none does).
inline int singular_power(double alpha, double beta, bool damped) {
    auto integer = [](double y) { return std::abs(y - std::round(y)) < 1e-9; };
    for (int d = 1; d <= 8; ++d)
        if (integer(d * (alpha + 1)) && (!damped || integer(d * (beta + 1)))) return d;
    return 4;
}

/// One step's contact-only change of the relative normal motion.
struct Increment {
    double dv = 0, dx = 0;
};

/// Catmull-Rom weights of the 4 nodes b..b+3 around u (in node units) on an
/// axis of n >= 4 nodes; at the ends the missing node is the quadratic
/// extrapolation of its three neighbours, which keeps third order.
struct Stencil {
    int b;
    double w[4];
};
inline Stencil stencil(double u, int n) {
    int i = static_cast<int>(u);
    i = i < 0 ? 0 : (i > n - 2 ? n - 2 : i);
    const double s = u - i, s2 = s * s, s3 = s2 * s;
    const double wm = 0.5 * (-s3 + 2 * s2 - s), w0 = 0.5 * (3 * s3 - 5 * s2 + 2);
    const double w1 = 0.5 * (-3 * s3 + 4 * s2 + s), w2 = 0.5 * (s3 - s2);
    if (i == 0) return {0, {w0 + 3 * wm, w1 - 3 * wm, w2 + wm, 0.0}};
    if (i == n - 2) return {n - 4, {0.0, wm + w2, w0 - 3 * w2, w1 + 3 * w2}};
    return {i - 1, {wm, w0, w1, w2}};
}

/// Bicubic (Catmull-Rom) interpolation of a grid at (x, v), inside its axes.
inline Increment interpolate(const Grid& g, double x, double v) {
    const Stencil sx = stencil((g.u_of(x) - g.x.lo) / g.x.step, g.x.n);
    const Stencil sv = stencil((g.w_of(v) - g.v.lo) / g.v.step, g.v.n);
    Increment r;
    for (int j = 0; j < 4; ++j) {
        const std::size_t row = g.index(sx.b, sv.b + j);
        double dv = 0, dx = 0;
        for (int i = 0; i < 4; ++i) {
            dv += sx.w[i] * g.dv[row + i];
            dx += sx.w[i] * g.dx[row + i];
        }
        r.dv += sv.w[j] * dv;
        r.dx += sv.w[j] * dx;
    }
    return r;
}

/// What a table was built for. Two contacts may share a table when these agree.
struct Identity {
    std::string law;                                    // registry name
    std::vector<std::pair<std::string, double>> params; // the law's parameters by registry name
    EndRule end = EndRule::overlap;
    double m_eff = 0; // kg
};
Identity identify(const Law& law, double m_eff);
/// "" when `want` may use a table built for `have`, else what differs
/// (e.g. "parameter a: table 0.4, scene 0.5"), every difference named.
std::string mismatch(const Identity& have, const Identity& want);

/// The "new motion table" (their section 5) of one contact type and step:
/// the change of the overlap rate (dv) and of the overlap beyond free motion
/// (dx = x(t+dt) - x(t) - v dt) over one step dt, caused by the contact alone.
///  - `contact`: states with overlap x in [0, x_max], rate v in [-v_max, v_max];
///    Where the contact ends inside the step (x < x_sep(v): the separation
///    strip, v < 0) the entries have a kink at the strip's edge that no
///    interpolation can follow; there, and wherever the interpolation
///    stencil reaches within `margin` cells of the strip, states are stepped
///    by the curve, which places the end exactly (table_covers below).
///    x_sep[j] is the edge on rate row j (0: no strip).
///  - `onset`: approaching states that touch within the step, x in
///    (-v dt, 0), stored against sigma = 1 + x/(v dt) in [0, 1] (the fraction
///    of the step spent in contact) and v in [0, v_max]: the onset inside a
///    step is a smooth function of sigma, not of x.
/// Read by bicubic (Catmull-Rom) interpolation (dem/table_motion.hpp).
class MotionIndex; // common/table_index.hpp

struct MotionTable {
    Identity id;
    double dt = 0;    // the table's step, s
    double v_max = 0; // m/s
    double x_max = 0; // m
    Grid contact, onset;
    std::vector<double> x_sep;         // one per contact.v node
    int margin = 2;                    // cells kept clear of the strip (see above)
    double requested_accuracy = 0;     // asked for: error / scale
    double err_dv = 0, err_dx = 0;     // measured max interpolation errors (absolute)
    double scale_dv = 0, scale_dx = 0; // max |dv|, |dx| over the table nodes
    double build_seconds = 0;
    long integrations = 0; // one-step integrations done to build and check it
    Curve curve;           // for states outside the grid (dem/table_motion.hpp)
    // Speed-dependent laws: the curves the fallback reads instead of `curve`
    // (which is then the family's member at v_max, for `table show`); empty
    // for speed-free laws.
    CurveFamily family;
    // The constant-time lookup structure derived from the grids, strip and
    // margin when the table is read or built (table::index_table); not in
    // the file. Null: the lookup builds its own.
    std::shared_ptr<const MotionIndex> index;
    double accuracy() const { return std::max(err_dv / scale_dv, err_dx / scale_dx); }
};

/// Whether the contact grid serves (x, v) (x >= 0): inside its axes, and
/// the interpolation stencil clear of the separation strip by `margin`
/// cells on each of its rate rows. Otherwise the curve steps the state.
inline bool table_covers(const MotionTable& t, double x, double v) {
    const Grid& g = t.contact;
    if (!(x <= g.x_scale && v >= g.v.lo && v <= g.v.hi())) return false;
    const Stencil sx = stencil((g.u_of(x) - g.x.lo) / g.x.step, g.x.n);
    const Stencil sv = stencil((v - g.v.lo) / g.v.step, g.v.n);
    const double first =
        g.x_of(std::max(0.0, g.x.at(sx.b - t.margin))); // nearest node used, less margin
    for (int j = 0; j < 4; ++j) {
        const double edge = t.x_sep[static_cast<std::size_t>(sv.b + j)];
        if (edge > 0 && !(first > edge)) return false;
    }
    return true;
}

/// The tables of one run, one entry per scene contact (contacts of the
/// same type share one table). Built or read by the caller (the command
/// line through reference/table_cache.hpp, or from files), handed to
/// dem::run in Options::tables; dem/ checks each against its contact.
struct TableSet {
    enum class Kind { motion, curve };
    Kind kind = Kind::motion;
    double table_dt = 0; // motion tables: the table step the run asked for
    std::vector<std::shared_ptr<const MotionTable>> motion; // kind motion
    std::vector<std::shared_ptr<const Curve>> curves;       // kind curve
    // kind curve, per contact: the family of a speed-dependent law (null for
    // the others; `curves` then holds its member at v_max).
    std::vector<std::shared_ptr<const CurveFamily>> families;
    std::vector<std::string> sources; // per contact: the file it came from, for messages
    // What getting them cost (reported apart from the run).
    double build_seconds = 0; // building the tables that were missing
    double load_seconds = 0;  // reading the ones found in files
    int built = 0, loaded = 0;
};

/// Files: magic, format version, a JSON header describing everything (law,
/// parameters, step, grid, accuracy, build cost, array names and sizes, a
/// checksum of the data), then the arrays as little-endian doubles. Written
/// atomically. Readers check every part and throw InputError naming the file
/// and what was expected.
/// A curve file holds a family when `family` is given and not empty (c is
/// then its member at v_max).
void write_curve(const std::string& path, const Curve& c, const CurveFamily* family = nullptr);
void write_motion_table(const std::string& path, const MotionTable& t);
/// `family` (if given) receives the file's family, empty when it has none.
Curve read_curve(const std::string& path, CurveFamily* family = nullptr);
MotionTable read_motion_table(const std::string& path);
/// The header of any table file, as indented JSON text (for `table show`).
std::string describe(const std::string& path);

const char* to_string(EndRule e);

} // namespace demlab::table
