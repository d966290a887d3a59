// `demlab study chung-ooi`: the eight single-impact benchmark tests of
// Chung & Ooi (2011), Granular Matter 13:643-656, solved by the frictional
// reference (reference/oblique) and set against the closed forms (Hertz for
// the normal tests, the rigid-body impulse theory for the oblique ones).
// The test definitions and what had to be assumed are in
// docs/friction-reference.md.
//
// Built so that fixed-step schemes join later: a test is a list of Points
// (each a reference::oblique::Problem and its abscissa), reference_curve()
// solves them, and run_study() takes engine results as final states of the
// same points (EngineCurve), measured by the same quantities().
#pragma once
#include "reference/oblique.hpp"

#include <string>
#include <vector>

namespace demlab::studies::chung_ooi {

namespace ob = reference::oblique;

struct Material {
    std::string name;
    double E = 0, nu = 0, rho = 0; // Pa, 1, kg/m^3
};

/// One impact of a test: its abscissa and the problem.
struct Point {
    double x = 0;
    ob::Problem problem;
    double target_restitution = 1; // the normal restitution the damping was set for
};

/// One material of one test: the curve the paper plots.
struct Case {
    int test = 0;
    std::string title;
    Material material;
    std::string xlabel;
    std::vector<Point> points;
};

/// What a point's rebound gives (from the final velocities only, so that an
/// engine's run is measured the same way). Contact frame at onset; the
/// tangential direction is the incident slip's (positive incident vt).
struct Quantities {
    double en = 0;             // normal restitution -vn'/vn
    double et = 0;             // tangential restitution of the centres u'/u (NaN when u = 0)
    double spin = 0;           // a's spin after, rad/s, positive along the incident slip's sense
    double vt = 0;             // slip velocity of the contact points after, m/s
    double psi1 = 0, psi2 = 0; // Thornton's normalised slip velocities, 2 vt/(mu (1+e) vn)
    double angle = 0;          // rebound angle of the contact point, atan(vt'/vn'), degrees
    double spin_n = 0;         // normalised spin r w' / (mu vn) (Chung & Ooi test 5)
};
Quantities quantities(const Point& p, const ob::Bodies& after);
/// The same, measured in the frame of the point's reference result `ref`
/// (no second solve).
Quantities quantities(const Point& p, const ob::Result& ref, const ob::Bodies& after);

struct Row {
    double x = 0;
    ob::Result ref;
    Quantities q, closed; // reference, closed form
    std::string check;    // "closed form" | "Hertz" | "normal reference" | "self-convergence"
    double error = 0, tolerance = 0;
    bool pass = false;
    std::string events; // the reference's events, e.g. "onset S max s S separation"
    // Normal tests: maximum overlap (m), contact duration (s) and maximum
    // force (N), reference and closed form.
    double xmax = 0, xmax_cf = 0, tc = 0, tc_cf = 0, fmax = 0, fmax_cf = 0;
};

struct Curve {
    Case c;
    std::vector<Row> rows;
    bool pass() const;
};

/// An engine's results on the points of one case (the lead's fixed-step
/// schemes): the bodies before and after each impact, in point order.
struct EngineCurve {
    std::string label; // e.g. "verlet dt 1e-7"
    int test = 0;
    std::string material;
    std::vector<ob::Bodies> before, after;
    std::string method;        // set by engine_curve
    int steps_per_contact = 0; // dt = the reference's contact duration / this
};

/// The largest differences between an engine's curve and the reference's
/// over the points: normal and tangential restitution, rebound spin as
/// r |dw| over the impact speed, rebound angle (degrees).
struct EngineError {
    double en = 0, et = 0, spin = 0, angle = 0;
};

struct Options {
    std::string out_dir = "out/study-chung-ooi";
    std::vector<int> tests = {1, 2, 3, 4, 5, 6, 7, 8};
    int points = 0; // per curve (0: each test's default)
    double rtol = 1e-13;
    bool plot = true;
    /// The fixed-step engine on every point, per method and step (dt = the
    /// point's reference contact duration / steps): none when empty.
    std::vector<std::string> engine_methods;
    std::vector<int> engine_steps = {50};
};

/// The cases of test n (1..8), with `points` points per curve (0: default).
std::vector<Case> cases(int test, int points = 0);
/// Tsuji damping a (force end rule: no attraction) giving restitution e.
double tsuji_damping_for(double e);
/// The reference curve of a case, each row checked against its closed form.
Curve reference_curve(const Case& c, double rtol);

/// The many-body engine (dem::run_many) on every point of a reference
/// curve, by `method` at dt = each point's contact duration / steps.
EngineCurve engine_curve(const Curve& c, const std::string& method, int steps);
/// An engine curve against the reference curve of the same case.
EngineError engine_error(const Curve& c, const EngineCurve& e);

struct StudyResult {
    std::vector<Curve> curves;
    std::vector<EngineCurve> engines;
    std::string plot_message;
    bool pass() const;
};
StudyResult run_study(const Options& opt, const std::vector<EngineCurve>& engines = {});
/// test-N.csv per test, chung-ooi.json, figures.
void write_outputs(const Options& opt, StudyResult& r);
std::string summary_text(const StudyResult& r);

} // namespace demlab::studies::chung_ooi
