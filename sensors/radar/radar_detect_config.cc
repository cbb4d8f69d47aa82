#include "sensors/radar/radar_detect_config.h"

#include <algorithm>
#include <cmath>

namespace whiteout::radar {

RadarDetectConfig ScaledToResolution(const RadarDetectConfig& config, double resolution_m,
                                     double reference_resolution_m) {
  RadarDetectConfig out = config;
  if (!(resolution_m > 0.0) || !(reference_resolution_m > 0.0)) return out;
  const double ratio = reference_resolution_m / resolution_m;
  // Scale the per-side training length, then rebuild an odd total.
  const int per_side = std::max(1, static_cast<int>(std::lround(config.TrainingBinsPerSide() * ratio)));
  out.window_bins = 2 * per_side + 1;
  out.guard_bins = std::max(0, static_cast<int>(std::lround(config.guard_bins * ratio)));
  out.window_resolution_m = resolution_m;
  return out;
}

}  // namespace whiteout::radar
