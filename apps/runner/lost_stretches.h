// The stretches of a repeat in which it was lost: after its first localization, each run of
// consecutive frames not localized. The benchmark tables quote how many there were, how long
// the longest lasted and whether the repeat found the map again (recovery).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace whiteout::runner {

struct LostStretch {
  size_t first_frame = 0, num_frames = 0;  // the frames not localized
  // From the last localized frame before to the first localized after (or to the last frame
  // of the drive when it never recovered).
  double seconds = 0.0;
  bool recovered = false;
};

struct LostStretchSummary {
  double seconds_to_first = -1.0;  // first frame to first localized frame; -1: never
  std::vector<LostStretch> stretches;
  double longest_seconds() const;
  bool all_recovered() const;
  std::string Describe() const;  // "2 lost stretches, longest 1.25 s, all recovered"
};

// `localized[i]` and `stamps_us[i]` describe live frame i (equal sizes).
LostStretchSummary FindLostStretches(const std::vector<bool>& localized,
                                     const std::vector<int64_t>& stamps_us);

}  // namespace whiteout::runner
