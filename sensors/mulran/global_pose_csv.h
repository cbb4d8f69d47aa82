// MulRan's ground truth, `global_pose.csv`: one line a pose, 13 comma-separated numbers,
// the stamp in nanoseconds then the 3x4 [R | t] of the vehicle (base_link) in the
// dataset's world frame, row major (r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz), as
// MulRan's file player parses it. No header.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"

namespace whiteout::mulran {

struct GlobalPose {
  int64_t t_ns = 0;
  geometry::SE3 T_world_base;
};

// Errors name the file and the line: a field count other than 13, a non-number, a
// rotation that is not one (|R^T R - I| > 1e-3), stamps not strictly increasing, no rows.
Result<std::vector<GlobalPose>> ReadGlobalPoseCsv(const std::filesystem::path& path);

// The pose at t_ns, interpolated on SE(3) between the two rows around it; none when t_ns
// lies outside the rows or the rows around it are more than `max_gap_ns` apart.
std::optional<geometry::SE3> InterpolateGlobalPose(std::span<const GlobalPose> poses, int64_t t_ns,
                                                   int64_t max_gap_ns = 1'000'000'000);

}  // namespace whiteout::mulran
