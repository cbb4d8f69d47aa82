// One Navtech radar sweep in polar form (the Oxford / Boreas polar PNG).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace whiteout::boreas {

// Range resolution of the Boreas Navtech: changed at the 2021-09-21 sensor upgrade.
inline constexpr double kRadarResolutionBeforeUpgradeM = 0.0596;
inline constexpr double kRadarResolutionAfterUpgradeM = 0.04381;
inline constexpr int64_t kRadarUpgradeUnixS = 1632182400;
inline constexpr double kRadarRangeOffsetM = -0.31;  // range_m = bin * res + offset
inline constexpr double kRadarEncoderTicks = 5600.0;  // angle = encoder / 5600 * 2 pi

struct RadarScan {
  int64_t stamp_us = 0;  // file name: time of azimuth floor(M/2) - 1
  int num_bins = 0;      // range bins per azimuth
  double resolution_m = kRadarResolutionBeforeUpgradeM;
  double range_offset_m = kRadarRangeOffsetM;
  std::vector<int64_t> azimuth_times_us;  // M entries
  std::vector<uint16_t> encoder;          // M entries
  std::vector<double> azimuths_rad;       // encoder / 5600 * 2 pi
  std::vector<uint8_t> valid;             // 255 = valid
  std::vector<uint8_t> power;             // M x num_bins, row-major; value / 255 = power

  int num_azimuths() const { return static_cast<int>(azimuth_times_us.size()); }
  const uint8_t* Row(int azimuth) const { return power.data() + size_t(azimuth) * num_bins; }
  double BinRange(int bin) const { return bin * resolution_m + range_offset_m; }
};

// The resolution of a Boreas radar scan taken at stamp_us (by date).
inline double BoreasRadarResolution(int64_t stamp_us) {
  return stamp_us / 1000000 < kRadarUpgradeUnixS ? kRadarResolutionBeforeUpgradeM
                                                 : kRadarResolutionAfterUpgradeM;
}

// Encoder value of an azimuth (the inverse of encoder / 5600 * 2 pi), for writers that
// only know angles; wraps into [0, 5600).
inline uint16_t RadarEncoderFromAzimuth(double azimuth_rad) {
  constexpr double kTwoPi = 6.283185307179586;
  double ticks = std::round(azimuth_rad / kTwoPi * kRadarEncoderTicks);
  ticks = std::fmod(ticks, kRadarEncoderTicks);
  if (ticks < 0) ticks += kRadarEncoderTicks;
  return static_cast<uint16_t>(ticks);
}

}  // namespace whiteout::boreas
