// The scans of a folder whose files are named by their stamp (`<t_us><ext>`).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace whiteout::sensors::internal {

// Stamps of every `<t><ext>` file in `dir`, ascending; an absent folder has none. Hidden
// files (editor or temp files) are skipped; other names must be timestamps; two files
// with one stamp are an error.
Result<std::vector<int64_t>> ListStamps(const std::filesystem::path& dir, const std::string& ext);

}  // namespace whiteout::sensors::internal
