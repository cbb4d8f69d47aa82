// One Embree ray query as both the static world and a sweep's moving agents trace it: a
// ray from `origin` along `dir` between near_m and far_m at motion-blur `time`, with no hit
// yet; alone or as one lane of a 16-ray packet.
#pragma once

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <cstddef>

namespace whiteout::sim::internal {

inline RTCRayHit MakeRayHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                            float near_m, float far_m, float time) {
  RTCRayHit rh;
  rh.ray.org_x = origin.x();
  rh.ray.org_y = origin.y();
  rh.ray.org_z = origin.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = near_m;
  rh.ray.tfar = far_m;
  rh.ray.time = time;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Lane i of a 16-ray packet, the same query as MakeRayHit.
inline void SetRayHit16Lane(RTCRayHit16& rh, size_t i, const Eigen::Vector3f& origin,
                            const Eigen::Vector3f& dir, float near_m, float far_m, float time) {
  rh.ray.org_x[i] = origin.x();
  rh.ray.org_y[i] = origin.y();
  rh.ray.org_z[i] = origin.z();
  rh.ray.dir_x[i] = dir.x();
  rh.ray.dir_y[i] = dir.y();
  rh.ray.dir_z[i] = dir.z();
  rh.ray.tnear[i] = near_m;
  rh.ray.tfar[i] = far_m;
  rh.ray.time[i] = time;
  rh.ray.mask[i] = 0xFFFFFFFFu;
  rh.ray.id[i] = static_cast<unsigned>(i);
  rh.ray.flags[i] = 0;
  rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace whiteout::sim::internal
