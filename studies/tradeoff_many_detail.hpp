// The writers of the many-body trade-off (tradeoff_many_output.cpp).
#pragma once
#include "studies/tradeoff_many.hpp"

#include <string>

namespace demlab::studies::tradeoff_many_detail {

/// tradeoff.csv (one row per point, then the reference's), tradeoff.json
/// and tradeoff.png into opt.out_dir; fills r.plot_message.
void write_outputs(const ManyTradeoffOptions& opt, ManyTradeoffResult& r);

/// Per target: "engine" when the cheapest point meeting it costs less wall
/// time than the reference, else "reference" (also when none meets it).
std::string cheaper(const ManyTradeoffResult& r, const Choice& c);

} // namespace demlab::studies::tradeoff_many_detail
