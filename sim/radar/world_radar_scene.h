// Adapts a World to the radar model: all surfaces along a ray with their radar material.
#pragma once

#include "sim/radar/radar_scene.h"
#include "sim/world/world.h"

namespace whiteout::sim {

class WorldRadarScene final : public RadarScene {
 public:
  explicit WorldRadarScene(const World& world) : world_(world) {}
  int Trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit, float far_m,
            std::span<RadarHit> out) const override;

 private:
  const World& world_;
};

}  // namespace whiteout::sim
