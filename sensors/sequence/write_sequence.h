// Writes any Sequence (a real folder, the simulator) as a Boreas folder:
// calib/T_applanix_lidar.txt (+ T_radar_lidar.txt), applanix/{lidar,radar}_poses.csv from
// the ground truth, lidar/<t>.bin and radar/<t>.png.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>

#include "core/base/result.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::sensors {

// Called after each frame with (frames written, frames in total, lidar + radar).
using WriteProgress = std::function<void(size_t frames_done, size_t frames_total)>;

// Everything goes into a hidden staging folder beside `out_dir` (each file itself
// written to a temp name and renamed), which is renamed to `out_dir` only once complete:
// a failure or crash never leaves a partial sequence under the final name. `out_dir`
// must not exist or be empty. Ground truth, when present, must have one row per frame
// (so that BoreasFolder::Open accepts the result).
Status WriteSequence(const Sequence& seq, const std::filesystem::path& out_dir,
                     const WriteProgress& progress = {});

}  // namespace whiteout::sensors
