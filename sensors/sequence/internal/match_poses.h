// Ground truth rows for frame stamps. Boreas writes one pose per frame at the frame's
// own stamp; a nanosecond pose file truncated to microseconds can differ by 1 us, so a
// small tolerance is allowed. No interpolation: a frame without its row is an error.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/boreas/pose.h"

namespace whiteout::sensors::internal {

inline constexpr int64_t kPoseMatchToleranceUs = 5;

// For each stamp (ascending), the pose (ascending t_us) nearest to it, which must lie
// within kPoseMatchToleranceUs. `what` names the pose source in the error message.
Result<std::vector<boreas::PoseRecord>> MatchPosesToFrames(
    std::span<const boreas::PoseRecord> poses, std::span<const int64_t> frame_times_us,
    const std::string& what);

}  // namespace whiteout::sensors::internal
