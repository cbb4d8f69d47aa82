#include "apps/runner/simulated_odometry.h"

#include "apps/runner/odometry_runner.h"
#include "eval/odometry_ground_truth.h"

namespace whiteout::runner {

Result<OdometryScore> ScoreOdometry(const sensors::Sequence& seq, const OdometryRunConfig& config) {
  const bool lidar = config.sensor == sensors::Sensor::kLidar;
  const auto gt_records = seq.GroundTruth(config.sensor);
  if (gt_records.empty())
    return Error{seq.Name() + ": no ground truth to score " + (lidar ? "lidar" : "radar") +
                 " odometry against"};
  auto run = RunOdometry(seq, config);
  if (!run.ok()) return run.error();
  const auto gt = lidar ? eval::OdometryGroundTruthSE3(gt_records,
                                                       seq.Calibration().T_applanix_lidar,
                                                       std::nullopt)
                        : eval::OdometryGroundTruthSE2(gt_records);
  const auto pred = ToDevkitPoses(*run, config.sensor);
  auto metric = eval::EvaluateOdometrySequence(
      gt, pred, lidar ? eval::OdometryDim::kSE3 : eval::OdometryDim::kSE2);
  if (!metric.ok()) return Error{seq.Name() + ": " + metric.error().message};
  OdometryScore score;
  score.metric = *metric;
  score.metric.sequence = seq.Name();
  score.num_frames = run->frames.size();
  score.num_failed = run->num_failed;
  score.seconds_per_frame =
      (run->seconds_preprocess + run->seconds_icp + run->seconds_map) / run->frames.size();
  return score;
}

}  // namespace whiteout::runner
