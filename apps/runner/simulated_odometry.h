// Odometry on a simulated drive, entirely in memory: the simulator serves frames through
// the Sequence interface, the runner estimates the trajectory, and the devkit metric
// scores it against the poses the frames were rendered from.
#pragma once

#include <string>

#include "apps/runner/odometry_config.h"
#include "core/base/result.h"
#include "eval/odometry_benchmark.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct OdometryScore {
  eval::SequenceOdometryResult metric;  // t_err %, r_err, segments, path length
  size_t num_frames = 0;
  size_t num_failed = 0;
  double seconds_per_frame = 0.0;  // preprocessing + CT-ICP + map, not the simulator
};

// Runs odometry over `seq` with `config` and evaluates it in SE(3) (lidar) or SE(2)
// (radar) against the sequence's ground truth.
Result<OdometryScore> ScoreOdometry(const sensors::Sequence& seq, const OdometryRunConfig& config);

}  // namespace whiteout::runner
