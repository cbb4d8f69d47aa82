// The devkit's odometry benchmark over folders: every <sequence>.txt in the prediction
// folder (sorted; anything after the first '_' in the name is ignored, as the devkit
// does for "boreas-..._params.txt") against the Boreas folder <gt_root>/<sequence>.
// Predictions are taken at the ground-truth stamps, interpolated (WNOA) where a stamp
// has no prediction. Sequence results are means over segments; the benchmark result
// is the mean over sequences.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "eval/odometry_metric.h"
#include "eval/stamped_pose.h"

namespace whiteout::eval {

struct SequenceOdometryResult {
  std::string sequence;
  size_t num_frames = 0;        // ground-truth frames evaluated
  size_t num_predictions = 0;   // poses in the prediction file
  size_t num_interpolated = 0;  // ground-truth stamps without a prediction at that stamp
  double path_length_m = 0;     // along the ground truth
  bool cropped_to_camera = false;
  bool cropped_to_predictions = false;  // see OdometryEvalOptions
  OdometryError error;
};

struct OdometryEvalOptions {
  // Ground-truth stamps further than this outside the predictions are an error.
  double max_extrapolation_s = 1.0;
  // Evaluate only the ground truth inside the predictions' time span (a partial run).
  // The devkit has no such mode: figures of a cropped run are not benchmark figures.
  bool crop_to_predictions = false;
};

struct OdometryBenchmarkResult {
  OdometryDim dim = OdometryDim::kSE3;
  std::vector<SequenceOdometryResult> sequences;
  double t_err_percent = 0;    // mean over sequences
  double r_err_deg_per_m = 0;  // mean over sequences
  double r_err_deg_per_100m() const { return 100.0 * r_err_deg_per_m; }
};

// One sequence from poses in memory.
Result<SequenceOdometryResult> EvaluateOdometrySequence(std::span<const StampedPose> gt,
                                                        std::span<const StampedPose> pred,
                                                        OdometryDim dim,
                                                        const OdometryEvalOptions& options = {});

// "boreas-2021-08-05-13-34_kstrongest.txt" -> "boreas-2021-08-05-13-34".
std::string SequenceNameOfPredictionFile(const std::filesystem::path& file);

// Every .txt in pred_dir; an error (naming the file) stops the benchmark.
Result<OdometryBenchmarkResult> EvaluateOdometryFolder(const std::filesystem::path& pred_dir,
                                                       const std::filesystem::path& gt_root,
                                                       OdometryDim dim,
                                                       const OdometryEvalOptions& options = {});

}  // namespace whiteout::eval
