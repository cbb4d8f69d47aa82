#include "eval/odometry_ground_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <system_error>

#include "core/geometry/boreas_convention.h"
#include "eval/internal/text_fields.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/pose_csv.h"

namespace whiteout::eval {
namespace {

namespace fs = std::filesystem;

size_t SearchSorted(std::span<const boreas::PoseRecord> poses, int64_t t_us) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t_us,
                                   [](const boreas::PoseRecord& p, int64_t t) { return p.t_us < t; });
  return static_cast<size_t>(it - poses.begin());
}

// np.round(x / pi) * pi (round half to even under the default rounding mode).
double RoundToPiMultiple(double angle_rad) {
  return std::nearbyint(angle_rad / std::numbers::pi) * std::numbers::pi;
}

// First and last camera stamps of the folder, from camera_poses.csv or camera/*.png.
Result<std::optional<CameraSpan>> ReadCameraSpan(const fs::path& dir) {
  const fs::path csv = dir / "applanix" / "camera_poses.csv";
  std::error_code ec;
  if (fs::exists(csv, ec)) {
    auto poses = boreas::ReadPoseCsv(csv);
    if (!poses.ok()) return poses.error();
    if (poses->empty()) return Error{csv.string() + ": no camera poses to crop the ground truth"};
    return std::optional<CameraSpan>(CameraSpan{poses->front().t_us, poses->back().t_us});
  }
  const fs::path folder = dir / "camera";
  if (!fs::is_directory(folder, ec)) return std::optional<CameraSpan>();
  std::vector<int64_t> stamps;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().extension() != ".png") continue;
    const auto t = internal::ParseInt64(entry.path().stem().string());
    if (!t) return Error{entry.path().string() + ": camera file name is not a timestamp"};
    stamps.push_back(*t);
  }
  if (ec) return Error{folder.string() + ": cannot list: " + ec.message()};
  if (stamps.empty()) return std::optional<CameraSpan>();
  const auto [lo, hi] = std::minmax_element(stamps.begin(), stamps.end());
  return std::optional<CameraSpan>(CameraSpan{*lo, *hi});
}

}  // namespace

std::vector<StampedPose> OdometryGroundTruthSE3(std::span<const boreas::PoseRecord> lidar_poses,
                                                const geometry::SE3& T_applanix_lidar,
                                                std::optional<CameraSpan> camera_span) {
  size_t begin = 0, end = lidar_poses.size();
  if (camera_span) {
    begin = SearchSorted(lidar_poses, camera_span->first_us);
    end = std::max(begin, SearchSorted(lidar_poses, camera_span->last_us));
  }
  std::vector<StampedPose> out;
  out.reserve(end - begin);
  for (size_t i = begin; i < end; ++i) {
    out.push_back({lidar_poses[i].t_us, T_applanix_lidar * lidar_poses[i].T_enu_sensor.Inverse()});
  }
  return out;
}

std::vector<StampedPose> OdometryGroundTruthSE2(std::span<const boreas::PoseRecord> radar_poses) {
  std::vector<StampedPose> out;
  out.reserve(radar_poses.size());
  for (const auto& p : radar_poses) {
    const Eigen::Vector3d planar(p.T_enu_sensor.Translation().x(),
                                 p.T_enu_sensor.Translation().y(), 0.0);
    const geometry::SE3 T_enu_radar = geometry::PoseFromBoreas(
        planar, RoundToPiMultiple(p.roll_rad), RoundToPiMultiple(p.pitch_rad), p.yaw_rad);
    out.push_back({p.t_us, T_enu_radar.Inverse()});
  }
  return out;
}

Result<OdometryGroundTruth> LoadOdometryGroundTruth(const fs::path& sequence_dir,
                                                    OdometryDim dim) {
  std::error_code ec;
  if (!fs::is_directory(sequence_dir, ec)) {
    return Error{sequence_dir.string() + ": no such sequence folder"};
  }
  OdometryGroundTruth gt;
  if (dim == OdometryDim::kSE2) {
    auto radar = boreas::ReadPoseCsv(sequence_dir / "applanix" / "radar_poses.csv");
    if (!radar.ok()) return radar.error();
    gt.poses = OdometryGroundTruthSE2(*radar);
    return gt;
  }
  auto lidar = boreas::ReadPoseCsv(sequence_dir / "applanix" / "lidar_poses.csv");
  if (!lidar.ok()) return lidar.error();
  auto T_applanix_lidar =
      boreas::ReadTransform(sequence_dir / "calib" / "T_applanix_lidar.txt");
  if (!T_applanix_lidar.ok()) return T_applanix_lidar.error();
  auto span = ReadCameraSpan(sequence_dir);
  if (!span.ok()) return span.error();
  gt.cropped_to_camera = span->has_value();
  gt.poses = OdometryGroundTruthSE3(*lidar, *T_applanix_lidar, *span);
  return gt;
}

}  // namespace whiteout::eval
