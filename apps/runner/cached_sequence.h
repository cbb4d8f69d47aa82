// A Sequence that remembers every radar scan it has served, so several odometry runs
// over one simulated drive (ablations of the estimator, not of the data) render each
// scan once. Lidar frames pass through: a 1 km drive's sweeps would take gigabytes.
#pragma once

#include <optional>
#include <vector>

#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

class RadarCachingSequence final : public sensors::Sequence {
 public:
  explicit RadarCachingSequence(const sensors::Sequence& inner)
      : inner_(inner), radar_(inner.FrameTimes(sensors::Sensor::kRadar).size()) {}

  std::string Name() const override { return inner_.Name(); }
  const boreas::Calibration& Calibration() const override { return inner_.Calibration(); }
  std::span<const int64_t> FrameTimes(sensors::Sensor s) const override {
    return inner_.FrameTimes(s);
  }
  Result<boreas::LidarScan> Lidar(size_t index) const override { return inner_.Lidar(index); }
  Result<boreas::RadarScan> Radar(size_t index) const override {
    if (index >= radar_.size()) return inner_.Radar(index);
    if (!radar_[index]) {
      auto scan = inner_.Radar(index);
      if (!scan.ok()) return scan.error();
      radar_[index] = std::move(*scan);
    }
    return *radar_[index];
  }
  std::span<const boreas::PoseRecord> GroundTruth(sensors::Sensor s) const override {
    return inner_.GroundTruth(s);
  }

 private:
  const sensors::Sequence& inner_;
  mutable std::vector<std::optional<boreas::RadarScan>> radar_;
};

}  // namespace whiteout::runner
