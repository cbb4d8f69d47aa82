// What the radar model needs from a scene: every surface along a ray, with its radar
// properties. A World (Embree) implements it through WorldRadarScene; tests use tiny
// analytic scenes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

namespace whiteout::sim {

struct RadarHit {
  float range_m = 0;
  float cos_incidence = 1;  // |cos| of the angle between ray and surface normal
  float reflectivity = 0;   // backscatter per unit area, relative
  float transmission = 0;   // fraction of power passing on to surfaces behind
  // Mirror-like facades (multipath): relative permittivity of a smooth wall material, 0
  // for surfaces that do not reflect specularly; unit normal facing the ray's origin.
  float permittivity = 0;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  // The surface's velocity (scene frame): a moving target's Doppler follows the relative
  // radial velocity.
  Eigen::Vector3f velocity = Eigen::Vector3f::Zero();
};

class RadarScene {
 public:
  virtual ~RadarScene() = default;
  // Up to out.size() surfaces along the ray (scene frame, unit direction) within far_m,
  // in increasing range; returns how many were written. Must be thread-safe.
  virtual int Trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit, float far_m,
                    std::span<RadarHit> out) const = 0;
  // The same at time t_us (the azimuth's time): scenes with moving objects place them
  // there; a static scene ignores it.
  virtual int TraceAt(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit, float far_m,
                      int64_t t_us, std::span<RadarHit> out) const {
    (void)t_us;
    return Trace(origin, dir_unit, far_m, out);
  }
};

}  // namespace whiteout::sim
