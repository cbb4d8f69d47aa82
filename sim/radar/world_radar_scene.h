// Adapts a World to the radar model: all surfaces along a ray with their radar material;
// with a SweepScene, also the moving objects at each azimuth's time, with their velocity.
#pragma once

#include <cstdint>

#include "sim/radar/radar_scene.h"
#include "sim/world/sweep_scene.h"
#include "sim/world/world.h"

namespace whiteout::sim {

class WorldRadarScene final : public RadarScene {
 public:
  explicit WorldRadarScene(const World& world) : world_(world) {}
  // The world with its traffic over one sweep; an azimuth stamped t_us is measured at
  // t_us + time_offset_us (a radar clock running behind).
  WorldRadarScene(const SweepScene& sweep, int64_t time_offset_us)
      : world_(sweep.world()), sweep_(&sweep), time_offset_us_(time_offset_us) {}
  int Trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit, float far_m,
            std::span<RadarHit> out) const override;
  int TraceAt(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit, float far_m,
              int64_t t_us, std::span<RadarHit> out) const override;

 private:
  int Convert(std::span<const SurfaceHit> hits, std::span<RadarHit> out) const;
  const World& world_;
  const SweepScene* sweep_ = nullptr;
  int64_t time_offset_us_ = 0;
};

}  // namespace whiteout::sim
