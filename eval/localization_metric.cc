#include "eval/localization_metric.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <system_error>

#include "core/geometry/boreas_convention.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/pose_csv.h"

namespace whiteout::eval {
namespace {

namespace fs = std::filesystem;
using geometry::SE3;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

const EnuPose* FindStamp(std::span<const EnuPose> poses, int64_t t_us) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t_us,
                                   [](const EnuPose& p, int64_t t) { return p.t_us < t; });
  return it != poses.end() && it->t_us == t_us ? &*it : nullptr;
}

const char* PosesFile(LocalizationSensor s) {
  return s == LocalizationSensor::kRadar ? "radar_poses.csv" : "lidar_poses.csv";
}

Result<std::vector<EnuPose>> LoadPoses(const fs::path& sequence_dir, LocalizationSensor s,
                                       bool se2) {
  auto records = boreas::ReadPoseCsv(sequence_dir / "applanix" / PosesFile(s));
  if (!records.ok()) return records.error();
  return LocalizationGroundTruth(*records, se2);
}

}  // namespace

LocalizationComponents LocalizationError(const SE3& T_pred_s1_s2, const SE3& T_gt_s1_s2,
                                         const SE3& T_applanix_s1) {
  const SE3 T = T_pred_s1_s2 * T_gt_s1_s2.Inverse();
  const SE3 Te = T_applanix_s1 * T * T_applanix_s1.Inverse();
  const auto rpy = geometry::BoreasRollPitchYawFromRotation(Te.Rotation());
  return {Te.Translation().x(), Te.Translation().y(), Te.Translation().z(),
          rpy.roll_rad * kDegPerRad, rpy.pitch_rad * kDegPerRad, rpy.yaw_rad * kDegPerRad};
}

std::vector<EnuPose> LocalizationGroundTruth(std::span<const boreas::PoseRecord> poses, bool se2) {
  std::vector<EnuPose> out;
  out.reserve(poses.size());
  for (const auto& p : poses) {
    if (!se2) {
      out.push_back({p.t_us, p.T_enu_sensor});
      continue;
    }
    const auto round_pi = [](double a) {
      return std::nearbyint(a / std::numbers::pi) * std::numbers::pi;
    };
    const Eigen::Vector3d planar(p.T_enu_sensor.Translation().x(),
                                 p.T_enu_sensor.Translation().y(), 0.0);
    out.push_back({p.t_us, geometry::PoseFromBoreas(planar, round_pi(p.roll_rad),
                                                    round_pi(p.pitch_rad), p.yaw_rad)});
  }
  return out;
}

Result<LocalizationResult> EvaluateLocalizationSequence(
    std::span<const LocalizationEstimate> estimates, std::span<const EnuPose> gt_test,
    std::span<const EnuPose> gt_ref, const SE3& T_applanix_s1) {
  if (estimates.empty()) return Error{"no localization estimates"};
  LocalizationResult r;
  r.num_estimates = estimates.size();
  r.num_test_frames = gt_test.size();
  LocalizationComponents sum_sq{};
  double consistency_sum = 0.0;
  const bool has_info = estimates.front().information.has_value();
  for (size_t j = 0; j < estimates.size(); ++j) {
    const auto& e = estimates[j];
    const EnuPose* s2 = FindStamp(gt_test, e.t_test_us);
    if (!s2) {
      return Error{fmt::format("estimate {}: t_test {} is not a ground-truth stamp of the test "
                               "sequence",
                               j + 1, e.t_test_us)};
    }
    const EnuPose* s1 = FindStamp(gt_ref, e.t_ref_us);
    if (!s1) {
      return Error{fmt::format("estimate {}: t_ref {} is not a ground-truth stamp of the map "
                               "sequence",
                               j + 1, e.t_ref_us)};
    }
    const SE3 T_gt_s1_s2 = s1->T_enu_sensor.Inverse() * s2->T_enu_sensor;
    const LocalizationComponents c = LocalizationError(e.T_s1_s2, T_gt_s1_s2, T_applanix_s1);
    for (size_t k = 0; k < 6; ++k) sum_sq[k] += c[k] * c[k];
    r.errors.push_back({e.t_test_us, e.t_ref_us, c});
    if (has_info) {
      const geometry::Vector6d xi = (e.T_s1_s2 * T_gt_s1_s2.Inverse()).Log();
      consistency_sum += xi.dot(*e.information * xi);
    }
  }
  const auto n = static_cast<double>(estimates.size());
  for (size_t k = 0; k < 6; ++k) r.rmse[k] = std::sqrt(sum_sq[k] / n);
  if (has_info) r.consistency = std::sqrt(std::max(0.0, consistency_sum / n / 6.0));
  // Never report inf or nan as a score: it means an input escaped the readers' checks.
  for (double x : r.rmse)
    if (!std::isfinite(x)) return Error{"the localization error is not finite"};
  if (r.consistency && !std::isfinite(*r.consistency))
    return Error{"the localization consistency is not finite"};
  return r;
}

Result<LocalizationBenchmarkResult> EvaluateLocalizationFolder(const fs::path& pred_dir,
                                                               const fs::path& gt_root,
                                                               const LocalizationOptions& options) {
  const bool radar = options.ref_sensor == LocalizationSensor::kRadar ||
                     options.test_sensor == LocalizationSensor::kRadar;
  if (radar && !options.se2) return Error{"radar localization is evaluated in SE(2)"};
  std::error_code ec;
  if (!fs::is_directory(pred_dir, ec)) return Error{pred_dir.string() + ": no such folder"};
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(pred_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("boreas-", 0) == 0 &&
        entry.path().extension() == ".txt")
      files.push_back(entry.path());
  }
  if (ec) return Error{pred_dir.string() + ": cannot list: " + ec.message()};
  if (files.empty()) return Error{pred_dir.string() + ": no boreas-*.txt localization files"};
  std::sort(files.begin(), files.end());

  auto gt_ref = LoadPoses(gt_root / options.ref_sequence, options.ref_sensor, options.se2);
  if (!gt_ref.ok()) return Error{"map sequence: " + gt_ref.error().message};

  LocalizationBenchmarkResult out;
  bool all_info = true;
  double consistency_sum = 0.0;
  for (const auto& file : files) {
    const std::string sequence = file.stem().string();
    const fs::path dir = gt_root / sequence;
    auto gt_test = LoadPoses(dir, options.test_sensor, options.se2);
    if (!gt_test.ok()) return Error{file.string() + ": ground truth: " + gt_test.error().message};
    auto calib = boreas::ReadCalibration(dir);
    if (!calib.ok()) return Error{file.string() + ": " + calib.error().message};
    SE3 T_applanix_s1 = calib->T_applanix_lidar;
    if (options.ref_sensor == LocalizationSensor::kRadar) {
      if (!calib->has_radar_lidar) {
        return Error{file.string() + ": " + (dir / "calib" / "T_radar_lidar.txt").string() +
                     " is needed for a radar map"};
      }
      T_applanix_s1 = calib->T_applanix_lidar * calib->T_radar_lidar.Inverse();
    }
    auto estimates = ReadLocalizationFile(file);
    if (!estimates.ok()) return estimates.error();
    auto r = EvaluateLocalizationSequence(*estimates, *gt_test, *gt_ref, T_applanix_s1);
    if (!r.ok()) return Error{file.string() + ": " + r.error().message};
    r->sequence = sequence;
    for (size_t k = 0; k < 6; ++k) out.rmse[k] += r->rmse[k];
    all_info = all_info && r->consistency.has_value();
    if (r->consistency) consistency_sum += *r->consistency;
    out.sequences.push_back(std::move(*r));
  }
  const auto n = static_cast<double>(out.sequences.size());
  for (auto& v : out.rmse) v /= n;
  if (all_info) out.consistency = consistency_sum / n;
  return out;
}

}  // namespace whiteout::eval
