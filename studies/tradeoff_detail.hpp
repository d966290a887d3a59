// Internal parts of the trade-off tool: the cached reference and the
// writers (tradeoff_reference.cpp, tradeoff_output.cpp).
#pragma once
#include "studies/tradeoff.hpp"

#include <string>

namespace demlab::studies::tradeoff_detail {

/// The calibrated scene and its reference, from the reference cache in
/// dir/reference-cache/ (studies/reference_cache.hpp); when solved rather
/// than found, also written to dir/reference/ in the contract format.
struct CalibratedReference {
    Scene scene; // target restitutions calibrated
    Result result;
    bool cached = false;
};
CalibratedReference cached_reference(const Scene& input, const reference::Options& opt,
                                     const std::string& dir);

/// Writes tradeoff.csv, tradeoff.json and the plots; fills plot_message.
void write_outputs(const Scene& scene, const TradeoffOptions& opt, TradeoffResult& r);

/// CSV text of every point (header documented in docs/tradeoff.md).
std::string points_csv(const TradeoffResult& r);

} // namespace demlab::studies::tradeoff_detail
