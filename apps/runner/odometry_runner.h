// Lidar or radar odometry over a whole sequence (real folder or simulator): a thin loop
// that reads each frame, preprocesses it (feature_source.h) and pushes it into
// core/pipeline's Odometry.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "apps/runner/feature_source.h"
#include "apps/runner/odometry_config.h"
#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "core/pipeline/odometry.h"
#include "eval/stamped_pose.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct OdometryRun {
  std::vector<pipeline::OdometryEstimate> frames;
  size_t num_failed = 0;  // frames kept on the motion prior because ICP failed
  geometry::SE3 T_rs;     // the extrinsic used
  double seconds_preprocess = 0.0, seconds_icp = 0.0, seconds_map = 0.0;
};

struct OdometryProgress {
  size_t done = 0, total = 0;
};
using ProgressCallback = std::function<void(const OdometryProgress&)>;

// Runs frames [first, first + count) of the sequence's sensor (count 0: to the end).
// An Error names the frame that could not be read; ICP failures are counted, not fatal.
Result<OdometryRun> RunOdometry(const sensors::Sequence& seq, const OdometryRunConfig& config,
                                size_t first = 0, size_t count = 0,
                                const ProgressCallback& progress = {});

// The frame range [first, end) RunOdometry visits, or an error naming the sequence.
Result<size_t> FrameRangeEnd(const sensors::Sequence& seq, sensors::Sensor sensor, size_t first,
                             size_t count);

// Copies the odometry's counters and timers into a run summary.
void Summarize(const pipeline::Odometry& odometry, const FeatureSource& features,
               OdometryRun* run);

// The devkit's prediction convention: T_vi for SE(3) lidar (v = applanix frame) and
// T_radar_i for SE(2) radar (as the 2D ground truth, which is the inverted radar poses).
std::vector<eval::StampedPose> ToDevkitPoses(const OdometryRun& run, sensors::Sensor sensor);

}  // namespace whiteout::runner
