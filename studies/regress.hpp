// Accuracy regression cases (`demlab regress`, docs/regress.md).
//
// A golden case is one scene run with one method at one step, scored
// against the reference solver. It stores every error figure measured, the
// reference's own error on that figure (the same figure between the
// reference and a repeat at 100x tighter tolerances) and the band the
// figure must stay in. `check` re-runs the case and classifies it:
//   ok        every figure inside its band
//   improved  none above its band, at least one below
//   regressed at least one above its band (or no longer measurable)
//   stale     the scene or a contact law changed since recording: the
//             figures are not comparable and are not compared.
#pragma once
#include "common/hash.hpp"
#include "common/scene.hpp"
#include "common/trajectory.hpp" // demlab::nan

#include <optional>
#include <string>
#include <vector>

namespace demlab::studies::regress {

inline constexpr int format_version = 1;

/// How bands are derived from a measured value E and the reference's error
/// on it R: half-width w = relative*|E| + R, capped by what the user asked
/// (tolerance*|E| + abs_tolerance, when either is given); lower end clamped
/// at 0 (errors are non-negative).
struct BandRule {
    double relative = 1e-3;                // rounding and platform slack, fixed
    std::optional<double> tolerance{};     // --tolerance REL: cap, relative
    std::optional<double> abs_tolerance{}; // --abs-tolerance A: cap, absolute (figure's unit)
};

struct Band {
    double lo = 0;
    double hi = 0;
    bool capped = false; // the user's cap made it narrower than the derived band
};
Band derive_band(double value, double reference_error, const BandRule& rule);

/// One error figure of a case. Per-episode figures name their contact and
/// the episode's index k among that contact's episodes (in onset order).
struct Figure {
    std::string name; // "position.max", "A-B#0.overlap", ...
    std::string unit; // "m", "1" (relative), "count"
    double value = 0; // NaN when not measurable (written as null)
    double reference_error = 0;
    Band band{};
    int contact = -1; // per-episode figures only: the pair's entry in Golden::contacts
    int episode = -1;
    double onset = 0; // reference onset time of the episode, s (for people)
};

/// What the golden file records about one contact: enough to tell whether
/// its law changed, and to show how.
struct ContactRecord {
    std::string a, b;
    std::string law;        // registry name
    std::string parameters; // canonical "k=2000 a=0.4 end=overlap ..."
    std::string hash;       // of `parameters` (and the law's type)
    std::optional<double> calibrated_damping{};
};

struct ReferenceSettings {
    double rtol = 1e-10;
    double atol = 1e-12;
};

/// One golden file.
struct Golden {
    std::string file;       // where it was read from / is written to
    std::string scene_path; // as stored: relative to the golden file's folder
    std::string scene_id;
    std::string scene_hash;      // of the file's text (informative)
    std::string definition_hash; // of the parsed scene without laws (staleness)
    std::vector<ContactRecord> contacts;
    std::string method;
    double dt = 0;
    ReferenceSettings reference{};
    BandRule rule{};
    std::string demlab_version;
    std::vector<Figure> figures;

    /// The scene file, resolved against the golden file's folder.
    std::string scene_file() const;
};

// --- golden files (regress_golden.cpp) ---

/// Reads a golden file; InputError naming the file and the key on any
/// missing or malformed entry (exit status 2).
Golden read_golden(const std::string& path);
Golden parse_golden(const std::string& text, const std::string& file);
/// The file's text: JSON, one figure per line, numbers round-trip exactly.
std::string golden_text(const Golden& g);
/// Writes g.file atomically.
void write_golden(const Golden& g);

// --- hashing and staleness (regress_compare.cpp) ---

// Hashes are common/hash.hpp's fnv1a_hex (FNV-1a 64 as 16 hex digits).
/// Canonical text of a contact's law: type, every parameter, end rule,
/// restitution target and its speed.
std::string law_parameters(const Contact& c);
/// Hash of the scene's definition except the laws: dimension, times,
/// gravity, bodies, walls, which pairs touch.
std::string definition_hash(const Scene& s);
std::vector<ContactRecord> contact_records(const Scene& s);
/// Why the golden case no longer describes the scene (empty: it does).
std::vector<std::string> stale_reasons(const Golden& g, const Scene& s);

// --- classification (regress_compare.cpp) ---

enum class Status { ok, improved, regressed, stale };
const char* to_string(Status s);

struct FigureCheck {
    std::string name;
    std::string unit;
    double old_value = 0;
    Band band{};
    double new_value = 0;
    Status status = Status::ok;
    std::string note;
};

struct CaseResult {
    std::string file;
    std::string scene_id;
    std::string method;
    double dt = 0;
    Status status = Status::ok;
    std::vector<FigureCheck> figures; // every figure compared (empty when stale)
    std::vector<std::string> notes;   // stale reasons, failures, informative changes
    double wall_s = 0;
};

/// One figure against its recorded value and band.
FigureCheck classify(const Figure& recorded, std::optional<double> now);
/// Every recorded figure against the new measurement (matched by name).
/// A recorded figure missing from `now` is regressed.
CaseResult compare(const Golden& g, const std::vector<Figure>& now);

} // namespace demlab::studies::regress
