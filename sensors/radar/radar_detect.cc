#include "sensors/radar/radar_detect.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

#include "sensors/radar/cfar.h"

namespace whiteout::radar {

Status ValidateConfig(const RadarDetectConfig& c) {
  auto bad = [](const std::string& what) { return Error{"radar detector config: " + what}; };
  if (c.window_bins < 3) return bad("window_bins must be >= 3, got " + std::to_string(c.window_bins));
  if (c.guard_bins < 0) return bad("guard_bins must be >= 0, got " + std::to_string(c.guard_bins));
  if (!std::isfinite(c.a) || !std::isfinite(c.b)) return bad("a and b must be finite");
  if (!(c.min_range_m >= 0.0) || !(c.max_range_m > c.min_range_m))
    return bad("need 0 <= min_range_m < max_range_m");
  if (!(c.window_resolution_m >= 0.0) || !std::isfinite(c.window_resolution_m))
    return bad("window_resolution_m must be >= 0 (0: bin counts as they are)");
  return Ok{};
}

struct RadarDetector::Scratch {
  std::vector<std::vector<RangePeak>> peaks;  // one list per azimuth, capacity reused
  tbb::enumerable_thread_specific<std::vector<int32_t>> prefix;
};

RadarDetector::RadarDetector(RadarDetectConfig config)
    : config_(config), scratch_(std::make_unique<Scratch>()) {}
RadarDetector::~RadarDetector() = default;
RadarDetector::RadarDetector(RadarDetector&&) noexcept = default;
RadarDetector& RadarDetector::operator=(RadarDetector&&) noexcept = default;

static Status ValidateScan(const boreas::RadarScan& scan) {
  const std::string where = "radar scan " + std::to_string(scan.stamp_us) + ": ";
  const size_t m = scan.azimuth_times_us.size();
  if (m == 0 || scan.num_bins <= 0) return Error{where + "empty scan (no azimuths or no range bins)"};
  if (scan.azimuths_rad.size() != m)
    return Error{where + "azimuths_rad has " + std::to_string(scan.azimuths_rad.size()) +
                 " entries for " + std::to_string(m) + " azimuth times"};
  if (scan.power.size() != m * size_t(scan.num_bins))
    return Error{where + "power has " + std::to_string(scan.power.size()) + " bytes, expected " +
                 std::to_string(m) + " x " + std::to_string(scan.num_bins)};
  if (!(scan.resolution_m > 0.0) || !std::isfinite(scan.range_offset_m))
    return Error{where + "bad range resolution or offset"};
  return Ok{};
}

Result<cloud::PointCloud> RadarDetector::Detect(const boreas::RadarScan& scan) {
  if (Status s = ValidateConfig(config_); !s) return s.error();
  if (Status s = ValidateScan(scan); !s) return s.error();

  const int m = scan.num_azimuths();
  const int n = scan.num_bins;
  const double res = scan.resolution_m, off = scan.range_offset_m;
  // Window and guard in this scan's own bins (their length in metres is the config's).
  const RadarDetectConfig config =
      config_.window_resolution_m > 0.0 && res != config_.window_resolution_m
          ? ScaledToResolution(config_, res, config_.window_resolution_m)
          : config_;
  const int first_bin = std::max(0, static_cast<int>(std::ceil((config_.min_range_m - off) / res)));
  const int last_bin = std::min(n - 1, static_cast<int>(std::floor((config_.max_range_m - off) / res)));

  auto& peaks = scratch_->peaks;
  peaks.resize(m);
  tbb::parallel_for(tbb::blocked_range<int>(0, m, 16), [&](const tbb::blocked_range<int>& r) {
    std::vector<int32_t>& prefix = scratch_->prefix.local();
    if (prefix.size() < size_t(n) + 1) prefix.resize(n + 1);
    for (int i = r.begin(); i != r.end(); ++i) {
      peaks[i].clear();
      if (!scan.valid.empty() && i < int(scan.valid.size()) && scan.valid[i] != 255) continue;
      DetectProfilePeaks(scan.Row(i), n, first_bin, last_bin, config, prefix.data(), &peaks[i]);
    }
  });

  size_t total = 0;
  for (const auto& p : peaks) total += p.size();
  cloud::PointCloud cloud;
  cloud.stamp_us = scan.stamp_us;
  cloud.points.reserve(total);
  for (int i = 0; i < m; ++i) {
    if (peaks[i].empty()) continue;
    const double c = std::cos(scan.azimuths_rad[i]), s = std::sin(scan.azimuths_rad[i]);
    const double dt_s = static_cast<double>(scan.azimuth_times_us[i] - scan.stamp_us) * 1e-6;
    for (const RangePeak& pk : peaks[i]) {
      const double r = pk.bin * res + off;
      if (r < config_.min_range_m || r > config_.max_range_m) continue;
      cloud::CloudPoint p;
      p.position = Eigen::Vector3f(static_cast<float>(r * c), static_cast<float>(r * s), 0.0f);
      p.score = 1.0f;
      p.intensity = pk.power;
      p.dt_s = dt_s;
      cloud.points.push_back(p);
    }
  }
  return cloud;
}

Result<cloud::PointCloud> DetectRadarTargets(const boreas::RadarScan& scan, const RadarDetectConfig& config) {
  RadarDetector detector(config);
  return detector.Detect(scan);
}

}  // namespace whiteout::radar
