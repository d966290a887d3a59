// `demlab advise SCENE [--target-error E]` (docs/advise.md): the method and
// step that reach a target error at least cost for the contacts this scene
// will see. The population of contacts (laws, mass and radius pairs, walls,
// impact speeds) comes from a short pilot run and the scene's own estimates
// (advise_population.cpp); each quantile of it is run as one single contact
// against the reference solver over a ladder of steps per method
// (advise_contact.cpp); the step must serve the hardest quantile
// (advise.cpp). Beside the advice: what the usual rules (t_c/50, LIGGGHTS'
// Rayleigh and Hertz criteria) choose and the errors they give
// (advise_rules.cpp), and a check on the scene itself where its reference
// is affordable (advise_check.cpp).
#pragma once
#include "common/laws.hpp"
#include "common/scene.hpp"
#include "common/score.hpp"
#include "common/score_many.hpp"
#include "reference/solver.hpp"
#include "studies/run_point.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace demlab::table {
struct TableSet;
}

namespace demlab::studies::advise {

/// The error of one contact, relative to the reference's: `restitution`
/// |e - e_ref| / e_ref, `overlap` |x_max - x_max,ref| / x_max,ref, and
/// `contact` the larger of the two (the default).
enum class Measure { contact, restitution, overlap };
const char* to_string(Measure m);
/// Throws InputError naming `flag` for anything else.
Measure parse_measure(const std::string& text, const std::string& flag);
double measure_of(const Errors& e, Measure m);

/// Two bodies of a contact type (B a wall when the type's `wall` is set).
struct MassPair {
    std::string label; // "lightest", "heaviest", or the declared pair's name
    double m_a = 0, r_a = 0, m_b = 0, r_b = 0; // m_b = infinite_mass: B is fixed
    double m_eff = 0, r_eff = 0;
};

/// One kind of contact of the scene: a declared pair, or what one detected
/// rule covers (body pairs, or bodies against one wall).
struct ContactType {
    std::string name; // the declared pair "A-B", or "body pairs", "bodies-wall W"
    std::string rule; // where the detected rule is (file:line), or empty
    Law law;          // target restitutions calibrated
    bool wall = false;
    /// Gravity pressing A into B along the contact normal during a contact
    /// (walls and fixed bodies; 0 between two free bodies), m/s^2.
    double gravity_normal = 0;
    std::vector<MassPair> pairs; // the extremes of the masses and radii it covers
    std::vector<double> speeds;  // impact speeds the pilot saw, sorted
    double speed_estimate = 0;   // the scene's own estimate (0: none)
    std::string estimate_how;    // how the estimate was found
    double youngs_modulus = nan, poisson_ratio = nan, density = nan; // materials (NaN: none)
    std::string note; // e.g. friction left out of the single contact
};

struct Pilot {
    bool ran = false;
    std::string method = "verlet";
    double dt = 0, end_time = 0; // the pilot's step and simulated span, s
    long steps = 0, episodes = 0;
    double wall_s = 0;
    std::string budget; // what bounded it
};

/// One single contact of the population: a type, a mass pair, a speed.
struct Quantile {
    std::size_t type = 0, pair = 0;
    std::string label; // e.g. "p95"
    double speed = 0;
    double collision_time = 0; // elastic closed-form estimate at `speed`, s
};

struct Population {
    Scene scene; // the scene with its target restitutions calibrated
    std::vector<ContactType> types;
    Pilot pilot;
    std::vector<Quantile> quantiles;
};

struct AdviseOptions {
    double target = 1e-3;
    Measure measure = Measure::contact;
    std::vector<std::string> methods;    // empty: every classic scheme the scene's engine runs
    double pilot_budget = 2e7;           // particle-steps of the pilot run
    double max_steps_per_contact = 4096; // the ladder's finest step: t_c,min / this
    double rayleigh_fraction = 0.1;      // dt = fraction x Rayleigh time (LIGGGHTS' example)
    double hertz_fraction = 0.1;         // dt = fraction x Hertz time
    std::optional<double> poisson_ratio; // for the Rayleigh time of a scene without materials
    bool check_scene = true;             // run the scene-level check where affordable
    unsigned threads = 0;
    bool verbose = true;
    reference::Options reference{};
    /// The scene check's reference only: a reference the solver cannot
    /// deliver to its stated accuracy (the many-body dashpot's smoothing) is
    /// refused (the check is skipped), or with warn used and its warning
    /// carried into the check's report.
    reference::Inaccuracy check_inaccuracy = reference::Inaccuracy::error;
};

/// One method at one step on one quantile.
struct Point {
    std::string method;
    double dt = 0;
    std::size_t quantile = 0;
    PointOutcome outcome;
    double error = nan, restitution_rel = nan, overlap_rel = nan;
    double evals_per_step = nan; // (force + Jacobian evaluations) / steps
};

/// A method's answer: the coarsest step of the ladder at which it meets the
/// target on every quantile (and on the two finer rungs), and its cost.
struct MethodAdvice {
    std::string method;
    double dt = nan;             // NaN: never meets the target on the ladder
    double worst_error = nan;    // at dt, over the quantiles
    double evals_per_step = nan; // at dt, the largest over the quantiles
    double cost_rate = nan;      // evals_per_step / dt: evaluations per contact per simulated s
    double best_error = nan;     // the smallest worst-quantile error on the ladder
    double best_error_dt = nan, best_error_cost_rate = nan;
    std::string hardest; // the quantile with the largest error at dt (or at best_error_dt)
    std::string refused; // why the method refused a contact (InputError), or empty
};

/// A usual rule's step with verlet, and the errors it gives.
struct Rule {
    std::string name;       // "t_c/50", "Rayleigh", "Hertz"
    std::string definition; // the formula and the values it used
    double time = nan;      // t_c, the Rayleigh time or the Hertz time, s (NaN: n/a)
    double fraction = nan;  // dt = fraction x time
    double dt = nan;
    std::vector<double> errors; // per quantile (NaN: the point failed)
    double worst_error = nan;
    std::string failure; // of the worst point, when one failed
    std::string not_applicable;
};

/// The scene-level check of one method and step (advise_check.cpp).
struct SceneCheck {
    std::string status = "pending"; // ok, misses (the target), failed, pending, skipped
    std::string method;
    double dt = nan;
    double error = nan;          // the measure, max over the scene's matched episodes
    double position_error = nan; // max |x - x_ref| / the reference's largest overlap
    int episodes = 0, episodes_reference = 0;
    double run_evals = nan, reference_evals = nan;
    std::string message;
};

/// The scene's own reference, solved once for every check. The scene-level
/// check lives in these two functions (advise_check.cpp): declared-pair
/// scenes by the few-body reference and score, many-body scenes by the
/// many-body reference (within a budget of events; "skipped" beyond it) and
/// score_many.
struct SceneReference {
    bool available = false;
    std::string pending;               // why not (available false)
    std::vector<std::string> warnings; // accepted under check_inaccuracy warn
    Result result;                     // a declared-pair scene's
    ManyRecord many;                   // a many-body scene's (its energy.csv too)
};
/// When the advice misses the target on the scene itself: the cheapest
/// (method, step) that meets it there, among each method's step and up to
/// twelve finer rungs of its ladder (by the single contacts' cost per
/// simulated second).
struct Refined {
    bool tried = false;
    std::string method;
    double dt = nan, cost_rate = nan;
    SceneCheck check; // of the chosen one (status ok), or of the last tried
    int checks = 0;   // scene runs tried
};
Refined refine_on_scene(const Scene& calibrated, const SceneReference& ref,
                        const std::vector<MethodAdvice>& methods, const AdviseOptions& opt,
                        Result* run = nullptr);

struct AdviseResult {
    std::string scene, scene_file, scene_hash;
    AdviseOptions options;
    Population population;
    std::vector<Point> points;
    std::vector<std::string> left_out; // per quantile: why its single contact was left out, or ""
    std::vector<MethodAdvice> methods;
    std::optional<std::size_t> best;   // index into methods
    double hardest_collision_time = 0; // smallest t_c over the quantiles
    double tc95 = nan;                 // t_c at the 95 % speed of the hardest type, s
    std::vector<Rule> rules;
    std::vector<SceneCheck> checks; // [0]: the advice; then the rules', where run
    SceneReference reference;       // of the checks (written to DIR/check/reference)
    Result advised_run;             // the check's run at the advice (DIR/check/run)
    Refined refined;                // the advice made to meet the target on the scene
};

/// LIGGGHTS' Rayleigh time (fix check/timestep/gran): pi r sqrt(rho/G) /
/// (0.1631 nu + 0.8766).
double rayleigh_time(double radius, double density, double shear_modulus, double poisson);
/// LIGGGHTS' Hertz time: 2.87 (m_eff^2 / (r_eff Y_eff^2 v_max))^0.2.
double hertz_time(double m_eff, double r_eff, double y_eff, double v_max);

/// The population of the scene's contacts (scene: as read, targets not yet
/// calibrated). Throws InputError when the scene has no contacts.
Population collect_population(const Scene& scene, const AdviseOptions& opt);

/// The single contact of a quantile: its scene (built in code) and
/// reference. The engine runs it at three onset phases (the free flight
/// before the impact lengthened by 0, 1/3 and 2/3 of the step): a fixed-step
/// error depends on where the onset falls within a step (Danby's free-motion
/// fraction), and one phase can sit at a lucky zero of it.
struct SingleContact {
    ContactType type;
    MassPair pair;
    double speed = 0;
    int dimension = 3;
    double end = 0; // the run's end (phase 0), s
    Scene scene;    // phase 0
    Result reference;
    std::string failure; // why the reference could not give one separated episode
    /// The curve methods' tables, built once per method: a normalised curve
    /// depends on the law and the mass, not on the step or the phase.
    struct Curves {
        std::mutex lock;
        std::map<std::string, std::shared_ptr<const table::TableSet>> sets;
    };
    std::shared_ptr<Curves> curves = std::make_shared<Curves>();
};
inline constexpr int onset_phases = 5;
SingleContact single_contact(const ContactType& t, const MassPair& p, double speed, int dimension,
                             const reference::Options& opt);
/// Runs `method` at dt on the single contact at every onset phase and
/// scores it: the largest error of the phases (any failure fails the point).
Point run_single(const SingleContact& sc, const std::string& method, double dt, Measure m);

/// The usual rules (needs collect_population's types and quantiles).
std::vector<Rule> usual_rules(const Scene& scene, const Population& pop,
                              const std::vector<SingleContact>& contacts, const AdviseOptions& opt,
                              double tc95);

SceneReference scene_reference(const Scene& calibrated, const AdviseOptions& opt);
/// The engine at (method, dt) on the scene against its reference; the run
/// goes to `run` when given.
SceneCheck check_on_scene(const Scene& calibrated, const SceneReference& ref,
                          const std::string& method, double dt, const AdviseOptions& opt,
                          Result* run = nullptr);

/// Everything; writes nothing (advise_output.cpp writes). Throws InputError
/// for bad options and for a target no method reaches on the ladder (the
/// message says the best reachable error, by which method, step and cost).
AdviseResult run_advise(const Scene& scene, const AdviseOptions& opt);

/// The printed table; the files advise.json, advise.csv, advise.txt and
/// advise.png (plot: what happened to the image, e.g. no gnuplot).
std::string text(const AdviseResult& r);
std::string plot(const AdviseResult& r, const std::string& image);
/// Returns plot()'s message.
std::string write(const AdviseResult& r, const std::string& dir);
/// Whether write() puts check/reference and check/run in the folder: a
/// declared-pairs scene whose advised run was checked against its reference.
bool writes_check_folders(const AdviseResult& r);

} // namespace demlab::studies::advise
