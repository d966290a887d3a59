// A many-body output folder (`demlab reference` or `demlab run` on a scene
// with [[fill]] blocks) read back for scoring: trajectory.csv, episodes.csv
// (one row per contact episode, written by both for scoring), energy.csv and
// summary.json, checked against the scene they are meant to be of.
#pragma once
#include "common/scene.hpp"
#include "common/score_many.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace demlab::studies {

/// episodes.csv: `a,b,onset,separation,max_overlap,t_max_overlap,
/// impact_speed,rebound_speed,restitution`, one row per episode in the
/// given order, shortest round-trip decimals; the figures an open episode
/// does not have yet are empty.
std::string episodes_csv(const Scene& scene, const std::vector<Episode>& episodes);

struct ManyFolder {
    ManyRecord record;
    nlohmann::json summary;
};

/// Reads DIR as a many-body folder of `scene`. InputError naming the file
/// and what was expected: a summary.json of another scene (its hash), a
/// folder of a declared-pair scene, a missing trajectory.csv (written up to
/// 64 bodies unless `--trajectory csv`), episodes.csv or energy.csv, a
/// malformed row.
ManyFolder read_many_folder(const std::string& dir, const Scene& scene);

} // namespace demlab::studies
