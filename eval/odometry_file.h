// The Boreas devkit's odometry prediction file: one line per frame,
// `timestamp_us` then the 12 row-major values of the top 3x4 of T_vi (the fixed frame
// expressed in the sensor frame, as the ground truth). One file per sequence,
// named <sequence>.txt.
#pragma once

#include <filesystem>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "eval/stamped_pose.h"

namespace whiteout::eval {

// Poses in file order. Errors name the file and line: a line without exactly 13
// fields, a field that is not a finite number, a time not after the previous line's,
// a 3x3 block that is not a rotation (|C^T C - I| > 1e-2 or det < 0), or no poses.
// Blank lines are skipped. The rotation is projected onto SO(3), as the devkit does.
Result<std::vector<StampedPose>> ReadOdometryFile(const std::filesystem::path& path);

// Writes every pose with round-trip precision; the file appears complete or not at all.
Status WriteOdometryFile(const std::filesystem::path& path, std::span<const StampedPose> poses);

}  // namespace whiteout::eval
