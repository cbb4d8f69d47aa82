// RADIATE's default-calib.yaml (from the RADIATE SDK's config/): each sensor's T
// [x, y, z] in metres and R [roll, pitch, yaw] in radians relative to the vehicle's
// reference, which is the radar when the file has no radar_calib section (the SDK's
// sample file has none: its lidar-to-radar transform is the lidar's own T, R).
//
// Frames, measured on the shared fog sequence (radar azimuth 0 falls on lidar +y, and
// radar azimuths turn clockwise): the reference (vehicle) frame is x forward, y left,
// z up; the Navtech polar frame x forward, y right, z down (as Boreas' radar); the
// Velodyne frame x right, y forward, z up (the sensor's native one).
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/calibration.h"

namespace whiteout::radiate {

// Errors name the file and the key (missing lidar_calib, a T or R without three finite
// numbers, unreadable YAML).
Result<boreas::Calibration> ReadRadiateCalibration(const std::filesystem::path& yaml);

}  // namespace whiteout::radiate
