// One RADIATE Navtech polar PNG as a boreas::RadarScan. RADIATE stores range bins as
// rows (576 x 0.173611 m) and azimuths as columns (400), 8-bit, no metadata; the scan is
// transposed to the Boreas layout (one row per azimuth).
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/radar_scan.h"

namespace whiteout::radiate {

inline constexpr double kRadiateResolutionM = 0.173611;
inline constexpr int kRadiateAzimuths = 400;
inline constexpr int kRadiateRangeBins = 576;
inline constexpr int64_t kRadiateNominalSweepUs = 250000;  // 4 Hz

// Azimuth i has angle i / 400 * 2 pi (encoder 14 i of 5600) and time
// stamp_us + (i - (400/2 - 1)) * sweep_period_us / 400: the frame time is taken to be
// the time of azimuth M/2 - 1, as a Boreas radar file's is (RADIATE documents no
// convention; mid-sweep halves the worst-case error). Range offset 0.
// Errors name the file: unreadable, not 8-bit single channel, not 576 x 400.
Result<boreas::RadarScan> ReadPolarScan(const std::filesystem::path& png, int64_t stamp_us,
                                        int64_t sweep_period_us = kRadiateNominalSweepUs);

}  // namespace whiteout::radiate
