// Reads the two kinds of ground-truth files a route needs (pose CSVs, 4x4 calib
// matrices) until the sensors/boreas readers can be shared with sim.
#pragma once

#include <filesystem>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "sensors/boreas/pose.h"

namespace whiteout::sim::internal {

// applanix/*_poses.csv; GPSTime in microseconds or 19-digit nanoseconds.
Result<std::vector<boreas::PoseRecord>> ReadPoseCsv(const std::filesystem::path& path);
// calib/T_*.txt: 16 whitespace-separated numbers, row major.
Result<geometry::SE3> ReadTransform(const std::filesystem::path& path);

}  // namespace whiteout::sim::internal
