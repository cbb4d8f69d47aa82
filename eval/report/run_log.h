// Per-frame timings that `whiteout odometry` and `whiteout repeat` print, read back from
// the <sequence>.log the demo saves beside each result (the commands' own output).
#pragma once

#include <filesystem>

#include "core/base/result.h"

namespace whiteout::eval::report {

// "... preprocessing A ms, CT-ICP B ms, map C ms a frame": A + B + C.
Result<double> OdometryMsPerFrame(const std::filesystem::path& log);
// "<live>-to-<map>: N of M frames localized (X ms a frame)": X.
Result<double> LocalizationMsPerFrame(const std::filesystem::path& log);

}  // namespace whiteout::eval::report
