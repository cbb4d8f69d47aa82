// Boreas ground truth files: applanix/{lidar,radar,camera}_poses.csv.
// Header: GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,
//         angvel_z,angvel_y,angvel_x
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "sensors/boreas/pose.h"

namespace whiteout::boreas {

inline constexpr std::array<std::string_view, 13> kPoseCsvColumns = {
    "GPSTime", "easting", "northing", "altitude", "vel_east", "vel_north", "vel_up",
    "roll",    "pitch",   "heading",  "angvel_z", "angvel_y", "angvel_x"};

// Times at or above this are nanoseconds (19 digits); below, microseconds (16 digits for
// real data, fewer for synthetic sequences that start near zero).
inline constexpr int64_t kPoseCsvNanosecondThreshold = 100'000'000'000'000'000;

// Reads every row, converting time to microseconds (the unit is detected per file from
// the first row) and attitude to T_enu_sensor with the Boreas convention. A header-only
// file gives no records. Errors name the file, and for a bad field its line and column:
// empty file, wrong header, missing column, non-numeric or non-finite field, mixed time
// units, times not increasing.
Result<std::vector<PoseRecord>> ReadPoseCsv(const std::filesystem::path& path);

// Writes the header and one row per record (temp file then rename), time in microseconds
// and every double in its shortest round-trip form, so ReadPoseCsv gives back the same
// values bit for bit. roll/pitch/yaw are written as stored when they reproduce
// T_enu_sensor's rotation, otherwise they are derived from it.
Status WritePoseCsv(std::span<const PoseRecord> poses, const std::filesystem::path& path);

// A self-consistent record from a transform: roll/pitch/yaw are extracted from the
// rotation and T_enu_sensor is rebuilt from them, so writing and reading it is exact.
PoseRecord PoseRecordFromTransform(int64_t t_us, const geometry::SE3& T_enu_sensor,
                                   const Eigen::Vector3d& velocity_enu,
                                   const Eigen::Vector3d& angular_velocity_sensor);

}  // namespace whiteout::boreas
