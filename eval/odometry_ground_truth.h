// Ground truth for the odometry metric, built from a Boreas sequence folder exactly as
// the devkit's `get_sequence_poses_gt`:
//  SE(3): T_vi = T_applanix_lidar inv(T_enu_lidar) at the lidar stamps, cropped to the
//         camera span [searchsorted(camera_first), searchsorted(camera_last));
//  SE(2): the radar poses inverted, with roll and pitch rounded to multiples of pi and
//         the altitude dropped (z = 0).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "eval/odometry_metric.h"
#include "eval/stamped_pose.h"
#include "sensors/boreas/pose.h"

namespace whiteout::eval {

struct CameraSpan {
  int64_t first_us = 0;
  int64_t last_us = 0;
};

// Lidar poses from index searchsorted(first_us) up to (excluding) searchsorted(last_us),
// as numpy's left searchsorted; the whole file when camera_span is empty.
std::vector<StampedPose> OdometryGroundTruthSE3(std::span<const boreas::PoseRecord> lidar_poses,
                                                const geometry::SE3& T_applanix_lidar,
                                                std::optional<CameraSpan> camera_span);

std::vector<StampedPose> OdometryGroundTruthSE2(std::span<const boreas::PoseRecord> radar_poses);

struct OdometryGroundTruth {
  std::vector<StampedPose> poses;
  // SE(3) only: false when the folder had no camera stamps (camera_poses.csv or
  // camera/*.png) and the lidar poses were used uncropped.
  bool cropped_to_camera = false;
};

// Reads applanix/lidar_poses.csv, calib/T_applanix_lidar.txt and the camera stamps
// (applanix/camera_poses.csv, else camera/<stamp>.png names) for SE(3), or
// applanix/radar_poses.csv for SE(2). Errors name the file.
Result<OdometryGroundTruth> LoadOdometryGroundTruth(const std::filesystem::path& sequence_dir,
                                                    OdometryDim dim);

}  // namespace whiteout::eval
