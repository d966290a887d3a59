// `demlab tradeoff` on a many-body scene: cli/tradeoff_many.cpp.
#pragma once
#include "common/scene.hpp"
#include "studies/tradeoff_many.hpp"

namespace demlab::cli {

void tradeoff_many(const Scene& scene, const studies::ManyTradeoffOptions& opt);

} // namespace demlab::cli
