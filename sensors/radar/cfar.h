// One azimuth's worth of detection: a CFAR-family threshold test on every cell, then
// peak detection (each run of consecutive detections collapses to its centroid).
#pragma once

#include <cstdint>
#include <vector>

#include "sensors/radar/radar_detect_config.h"

namespace whiteout::radar {

struct RangePeak {
  double bin = 0.0;      // centroid of the run of detected cells, fractional bin index
  float power = 0.0f;    // the run's largest normalized power, in [0, 1]
};

// Tests cells first_bin..last_bin (inclusive) of an 8-bit power profile (value / 255 is
// normalized power) and appends one peak per run of detections to `peaks`. Training
// windows may reach outside [first_bin, last_bin]; they are clipped to the profile, and a
// side with no cells left drops out of the statistic. `prefix_scratch` must hold
// num_bins + 1 entries. Does not allocate unless `peaks` grows past its capacity.
void DetectProfilePeaks(const uint8_t* power, int num_bins, int first_bin, int last_bin,
                        const RadarDetectConfig& config, int32_t* prefix_scratch,
                        std::vector<RangePeak>* peaks);

}  // namespace whiteout::radar
