// A Sequence that remembers the frames it has served, so several odometry runs over one
// simulated drive (ablations of the estimator, not of the data) render each frame once.
// Lidar caching is optional: a 1 km drive's sweeps take gigabytes.
#pragma once

#include <optional>
#include <vector>

#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

class CachingSequence final : public sensors::Sequence {
 public:
  CachingSequence(const sensors::Sequence& inner, bool cache_lidar, bool cache_radar)
      : inner_(inner),
        lidar_(cache_lidar ? inner.FrameTimes(sensors::Sensor::kLidar).size() : 0),
        radar_(cache_radar ? inner.FrameTimes(sensors::Sensor::kRadar).size() : 0) {}

  std::string Name() const override { return inner_.Name(); }
  const boreas::Calibration& Calibration() const override { return inner_.Calibration(); }
  std::span<const int64_t> FrameTimes(sensors::Sensor s) const override {
    return inner_.FrameTimes(s);
  }
  Result<boreas::LidarScan> Lidar(size_t index) const override {
    return Cached(lidar_, index, [&] { return inner_.Lidar(index); });
  }
  Result<boreas::RadarScan> Radar(size_t index) const override {
    return Cached(radar_, index, [&] { return inner_.Radar(index); });
  }
  std::span<const boreas::PoseRecord> GroundTruth(sensors::Sensor s) const override {
    return inner_.GroundTruth(s);
  }

 private:
  template <typename Scan, typename Render>
  static Result<Scan> Cached(std::vector<std::optional<Scan>>& cache, size_t index,
                             Render render) {
    if (index >= cache.size()) return render();
    if (!cache[index]) {
      auto scan = render();
      if (!scan.ok()) return scan.error();
      cache[index] = std::move(*scan);
    }
    return *cache[index];
  }

  const sensors::Sequence& inner_;
  mutable std::vector<std::optional<boreas::LidarScan>> lidar_;
  mutable std::vector<std::optional<boreas::RadarScan>> radar_;
};

}  // namespace whiteout::runner
