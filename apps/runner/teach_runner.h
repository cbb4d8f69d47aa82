// Teach (paper, Sec. III-A): odometry over the teach sequence builds the topometric map.
// A vertex is added when the robot has moved 10 m or turned 30 deg from the latest one;
// the edge between them is the odometry T_{k+1,k} with its covariance compounded frame by
// frame, and each vertex keeps the last 3 motion-compensated scans in its frame.
#pragma once

#include <functional>

#include "apps/runner/odometry_config.h"
#include "apps/runner/odometry_runner.h"
#include "core/base/result.h"
#include "core/map/pose_graph.h"
#include "core/map/submap.h"
#include "core/map/uncertain_transform.h"
#include "core/map/vertex_policy.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct TeachConfig {
  OdometryConfig odometry;
  map::VertexPolicyConfig vertex;
  map::SubmapConfig submap;

  static TeachConfig Lidar();
  static TeachConfig Radar();  // radar submaps at the radar map's 1 m density
};

struct TeachResult {
  map::PoseGraph graph;  // run map::kTeachRun, sensor and mounting set
  OdometryRun odometry;
};

Result<TeachResult> RunTeach(const sensors::Sequence& seq, const TeachConfig& config,
                             const std::function<void(const OdometryProgress&)>& progress = {});

// The odometry from a reference frame a to the live frame r, T_ra, with each frame's
// covariance (CT-ICP's, of T_{i,i-1} given the locked previous state; a wide one where the
// frame was not registered) compounded frame by frame.
class OdometrySince {
 public:
  void Reset(const OdometryFrame& a);
  void Add(const OdometryFrame& frame);  // T_ra <- T_{r,prev} T_{prev,a}
  const map::UncertainTransform& T_ra() const { return T_ra_; }
  const geometry::SE3& T_a0() const { return T_a0_; }

 private:
  geometry::SE3 T_a0_, T_prev0_;
  map::UncertainTransform T_ra_;
};

}  // namespace whiteout::runner
