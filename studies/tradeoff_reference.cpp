// The trade-off tool's reference: the one reference cache
// (studies/reference_cache.hpp) in a folder of the output folder.
#include "common/output.hpp"
#include "studies/reference_cache.hpp"
#include "studies/tradeoff_detail.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace demlab::studies::tradeoff_detail {

CalibratedReference cached_reference(const Scene& input, const reference::Options& opt,
                                     const std::string& dir) {
    namespace fs = std::filesystem;
    ReferenceCache cache((fs::path(dir) / "reference-cache").string());
    bool solved = false;
    const auto ref = cache.get(input, opt, false, &solved);
    CalibratedReference out{reference::with_calibration(input, ref->calibrated), ref->result,
                            !solved};
    if (solved)
        write_result((fs::path(dir) / "reference").string(), out.scene, out.result,
                     summary_json(out.scene, out.result));
    return out;
}

} // namespace demlab::studies::tradeoff_detail
