// Radar preprocessing: polar scan -> Cartesian point targets in the sensor frame.
// Per azimuth: CFAR-family detection (BFAR with the GO statistic by default), peak
// detection, range limits; each target carries its own azimuth's time.
#pragma once

#include <memory>

#include "core/base/result.h"
#include "core/cloud/point_cloud.h"
#include "sensors/boreas/radar_scan.h"
#include "sensors/radar/radar_detect_config.h"

namespace whiteout::radar {

// Checks a configuration; the message names the bad field.
Status ValidateConfig(const RadarDetectConfig& config);

// Holds scratch buffers so repeated calls do not allocate once warmed up.
// Not thread-safe: one detector per thread of callers (it parallelizes internally).
class RadarDetector {
 public:
  explicit RadarDetector(RadarDetectConfig config = {});
  ~RadarDetector();
  RadarDetector(RadarDetector&&) noexcept;
  RadarDetector& operator=(RadarDetector&&) noexcept;

  // Targets at x = r cos(azimuth), y = r sin(azimuth), z = 0 in the radar frame,
  // r = centroid_bin * resolution + range_offset; intensity = the run's peak power in
  // [0, 1]; score 1; normal zero; dt_s = azimuth time - scan stamp. Window and guard are
  // rescaled from config().window_resolution_m to the scan's own resolution_m.
  Result<cloud::PointCloud> Detect(const boreas::RadarScan& scan);

  const RadarDetectConfig& config() const { return config_; }

 private:
  struct Scratch;
  RadarDetectConfig config_;
  std::unique_ptr<Scratch> scratch_;
};

// One-shot convenience over RadarDetector.
Result<cloud::PointCloud> DetectRadarTargets(const boreas::RadarScan& scan,
                                             const RadarDetectConfig& config = {});

}  // namespace whiteout::radar
