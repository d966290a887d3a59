// `demlab reference` on a many-body scene (Scene::detected):
// cli/reference_many.cpp.
#pragma once
#include "common/scene.hpp"
#include "reference/many.hpp"

#include <string>

namespace demlab::cli {

/// Solves and writes trajectory.csv (up to 64 bodies), events.csv (up to
/// 64), energy.csv and summary.json ("bodies", "contact_statistics"; above
/// 64 bodies no "contacts") into dir, staged and swapped in whole.
void reference_many_scene(const Scene& scene, const reference::ManyOptions& opt,
                          const std::string& dir, const std::string& method);

} // namespace demlab::cli
