#include "sensors/sequence/internal/match_poses.h"

#include <algorithm>
#include <cstdlib>

namespace whiteout::sensors::internal {

Result<std::vector<boreas::PoseRecord>> MatchPosesToFrames(
    std::span<const boreas::PoseRecord> poses, std::span<const int64_t> frame_times_us,
    const std::string& what) {
  std::vector<boreas::PoseRecord> out;
  out.reserve(frame_times_us.size());
  for (const int64_t t : frame_times_us) {
    const auto it = std::lower_bound(
        poses.begin(), poses.end(), t,
        [](const boreas::PoseRecord& p, int64_t stamp) { return p.t_us < stamp; });
    const boreas::PoseRecord* best = nullptr;
    if (it != poses.end()) best = &*it;
    if (it != poses.begin()) {
      const boreas::PoseRecord* prev = &*(it - 1);
      if (!best || std::llabs(prev->t_us - t) < std::llabs(best->t_us - t)) best = prev;
    }
    if (!best || std::llabs(best->t_us - t) > kPoseMatchToleranceUs) {
      return Error{what + ": no pose within " + std::to_string(kPoseMatchToleranceUs) +
                   " us of frame " + std::to_string(t) +
                   (best ? " (nearest at " + std::to_string(best->t_us) + ")" : std::string())};
    }
    out.push_back(*best);
  }
  return out;
}

}  // namespace whiteout::sensors::internal
