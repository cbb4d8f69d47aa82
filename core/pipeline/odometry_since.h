// The odometry from a reference frame a to the live frame r, T_ra, with each scan's
// covariance (CT-ICP's, of T_{i,i-1} given the locked previous state; a wide one where the
// scan was not registered) compounded scan by scan. Teach uses it for the edge from the
// latest vertex, repeat for the prior from the last localized scan.
#pragma once

#include "core/geometry/se3.h"
#include "core/map/uncertain_transform.h"
#include "core/pipeline/odometry.h"

namespace whiteout::pipeline {

class OdometrySince {
 public:
  void Reset(const OdometryEstimate& a);
  void Add(const OdometryEstimate& estimate);  // T_ra <- T_{r,prev} T_{prev,a}
  const map::UncertainTransform& T_ra() const { return T_ra_; }
  const geometry::SE3& T_a0() const { return T_a0_; }
  // The path driven from a to r: the sum of the scans' translation increments.
  double path_m() const { return path_m_; }

 private:
  geometry::SE3 T_a0_, T_prev0_;
  map::UncertainTransform T_ra_;
  double path_m_ = 0.0;
};

}  // namespace whiteout::pipeline
