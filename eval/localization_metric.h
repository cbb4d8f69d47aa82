// The Boreas devkit's metric-localization evaluation (pyboreas eval/localization.py):
// for each live frame, T = T_pred_s1_s2 inv(T_gt_s1_s2) with
// T_gt_s1_s2 = inv(T_enu_s1) T_enu_s2, moved to the applanix frame
// Te = T_a_s1 T T_s1_a; x (lateral), y (longitudinal), z and roll, pitch, yaw (heading)
// of Te; RMSE of each component over the sequence, then the mean over sequences.
// Consistency, when inverse covariances are given: sqrt(mean(xi^T Sigma^-1 xi) / 6),
// xi = Log(T) in the sensor frame. Radar is evaluated in SE(2): the ground-truth poses
// lose z and have roll and pitch rounded to multiples of pi.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "eval/localization_file.h"
#include "sensors/boreas/pose.h"

namespace whiteout::eval {

// Components of one error: x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg.
using LocalizationComponents = std::array<double, 6>;

// Te's components for one estimate; T_applanix_s1 maps the ref sensor frame to applanix.
LocalizationComponents LocalizationError(const geometry::SE3& T_pred_s1_s2,
                                         const geometry::SE3& T_gt_s1_s2,
                                         const geometry::SE3& T_applanix_s1);

struct EnuPose {
  int64_t t_us = 0;
  geometry::SE3 T_enu_sensor;
};

// Ground-truth poses as the devkit reads them; se2 drops z and rounds roll and pitch.
std::vector<EnuPose> LocalizationGroundTruth(std::span<const boreas::PoseRecord> poses, bool se2);

// One estimate's error, for per-frame plots and error files.
struct EstimateError {
  int64_t t_test_us = 0;
  int64_t t_ref_us = 0;
  LocalizationComponents error{};
};

struct LocalizationResult {
  std::string sequence;
  size_t num_estimates = 0;
  size_t num_test_frames = 0;   // ground-truth frames of the test sensor
  LocalizationComponents rmse{};  // lateral, longitudinal, vertical (m); roll, pitch, heading (deg)
  std::optional<double> consistency;
  std::vector<EstimateError> errors;  // one per estimate, in file order
};

// Every estimate's t_test must be a stamp of gt_test and its t_ref one of gt_ref
// (exactly, as the devkit checks); otherwise an error naming the estimate.
Result<LocalizationResult> EvaluateLocalizationSequence(
    std::span<const LocalizationEstimate> estimates, std::span<const EnuPose> gt_test,
    std::span<const EnuPose> gt_ref, const geometry::SE3& T_applanix_s1);

enum class LocalizationSensor { kLidar, kRadar };

struct LocalizationOptions {
  std::string ref_sequence;  // the map (teach) sequence, e.g. "boreas-2020-11-26-13-58"
  LocalizationSensor ref_sensor = LocalizationSensor::kLidar;
  LocalizationSensor test_sensor = LocalizationSensor::kLidar;
  bool se2 = false;  // required when either sensor is radar, as the devkit asserts
};

struct LocalizationBenchmarkResult {
  std::vector<LocalizationResult> sequences;
  LocalizationComponents rmse{};     // mean over sequences
  std::optional<double> consistency;  // mean over sequences, when every file has covariances
};

// Every boreas-*.txt in pred_dir (sorted) against <gt_root>/<stem>; the reference poses
// come from <gt_root>/<ref_sequence>, T_applanix_s1 from the test sequence's calib.
Result<LocalizationBenchmarkResult> EvaluateLocalizationFolder(
    const std::filesystem::path& pred_dir, const std::filesystem::path& gt_root,
    const LocalizationOptions& options);

}  // namespace whiteout::eval
