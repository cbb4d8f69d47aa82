// One Embree ray query as both the static world and a sweep's moving agents trace it: a
// single ray from `origin` along `dir` between near_m and far_m at motion-blur `time`,
// with no hit yet.
#pragma once

#include <embree3/rtcore.h>

#include <Eigen/Core>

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

}  // namespace whiteout::sim::internal
