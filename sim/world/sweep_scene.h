// The world and its moving objects over one sensor sweep [t0_s, t1_s]. Every agent near the
// sensor is an Embree instance of its prototype's mesh with motion blur: its exact pose at
// kTimeSteps instants of the sweep, interpolated by Embree (rotation as a quaternion) at
// each ray's own time. A ray cast at t meets each moving object where it is at t, and
// neither the static world's BVH nor the prototypes' are rebuilt: a sweep commits one
// small scene of instances.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>

#include "sim/world/traffic.h"
#include "sim/world/world.h"

namespace whiteout::sim {

class SweepScene {
 public:
  // 9 instants over a 0.25 s radar sweep are 31 ms apart: a car at 14 m/s moves 0.44 m
  // between them, on a 20 m radius turn 5 mm off the chord.
  static constexpr int kTimeSteps = 9;

  // traffic null (or no agent within radius_m of center_local): the static world alone,
  // hits identical to World's. Agents are included when on the road at t0_s or t1_s.
  SweepScene(const World& world, const Traffic* traffic, double t0_s, double t1_s,
             const Eigen::Vector3d& center_local, double radius_m);
  ~SweepScene();
  SweepScene(const SweepScene&) = delete;
  SweepScene& operator=(const SweepScene&) = delete;

  const World& world() const { return world_; }
  int num_moving() const;

  // As World's, with the moving objects placed at time t_s (clamped to the sweep).
  std::optional<SurfaceHit> FirstHit(const Eigen::Vector3f& origin_local, const Eigen::Vector3f& dir_unit,
                                     float near_m, float far_m, double t_s) const;
  void FirstHitPacket(const Eigen::Vector3f& origin_local, std::span<const Eigen::Vector3f> dirs,
                      float near_m, float far_m, double t_s,
                      std::span<std::optional<SurfaceHit>> out) const;
  int AllHits(const Eigen::Vector3f& origin_local, const Eigen::Vector3f& dir_unit, float far_m,
              double t_s, std::span<SurfaceHit> out) const;

  struct Impl;

 private:
  const World& world_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace whiteout::sim
