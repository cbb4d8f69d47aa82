// A RADIATE sequence's radar: <folder>/Navtech_Polar.txt and <folder>/Navtech_Polar/NNNNNN.png.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/base/result.h"
#include "sensors/boreas/radar_scan.h"
#include "sensors/radiate/radiate_timestamps.h"

namespace whiteout::radiate {

class RadiateRadarFolder {
 public:
  // Reads the timestamp file; scans are read on demand. Errors name the file.
  static Result<RadiateRadarFolder> Open(const std::filesystem::path& folder);

  size_t size() const { return frames_.size(); }
  int64_t StampUs(size_t i) const;
  // Sweep period of frame i from consecutive frame times (the previous gap for the last
  // frame; 250 ms for a single-frame sequence).
  int64_t SweepPeriodUs(size_t i) const;
  std::filesystem::path PngPath(size_t i) const;
  Result<boreas::RadarScan> Scan(size_t i) const;

 private:
  std::filesystem::path folder_;
  std::vector<FrameTime> frames_;
};

}  // namespace whiteout::radiate
