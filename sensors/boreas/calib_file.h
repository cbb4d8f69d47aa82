// Boreas calibration files: calib/T_*.txt, a 4x4 matrix, whitespace separated, row major.
#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "sensors/boreas/calibration.h"

namespace whiteout::boreas {

// Exactly 16 finite numbers; anything else is an error naming the file.
Result<Eigen::Matrix4d> ReadMatrix4(const std::filesystem::path& path);
// Four lines of four numbers in shortest round-trip form (temp file then rename), so
// ReadMatrix4 returns the same doubles.
Status WriteMatrix4(const Eigen::Matrix4d& m, const std::filesystem::path& path);

// A rigid transform: bottom row 0 0 0 1 and a rotation block orthonormal to 1e-3 (the
// published files are rounded), which is then projected onto SO(3).
Result<geometry::SE3> ReadTransform(const std::filesystem::path& path);
Status WriteTransform(const geometry::SE3& T, const std::filesystem::path& path);

// calib/T_applanix_lidar.txt (required) and calib/T_radar_lidar.txt (optional) of a
// sequence folder.
Result<Calibration> ReadCalibration(const std::filesystem::path& sequence_dir);
// Writes calib/T_applanix_lidar.txt, and calib/T_radar_lidar.txt when has_radar_lidar.
Status WriteCalibration(const Calibration& calib, const std::filesystem::path& sequence_dir);

}  // namespace whiteout::boreas
