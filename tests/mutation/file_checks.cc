#include "tests/mutation/file_checks.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "apps/runner/odometry_config.h"
#include "core/map/map_io.h"
#include "eval/localization_file.h"
#include "eval/odometry_file.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/boreas/radar_png.h"
#include "sensors/radiate/radiate_polar_scan.h"

namespace whiteout::mutation {

namespace {

// Plausibility bounds of the corpus' data (a car-mounted sensor on a Boreas drive).
constexpr double kMaxLidarRangeM = 500.0;  // the Alpha Prime reaches 300 m
constexpr double kMaxSubmapExtentM = 1e4;
constexpr double kMaxCalibTranslationM = 100.0;

template <typename T>
Verdict Judge(const Result<T>& r, const CorpusFile& file, std::string (*plausible)(const T&)) {
  if (!r.ok()) {
    const std::string& m = r.error().message;
    const bool named = m.find(file.root.string()) != std::string::npos ||
                       m.find(file.path.filename().string()) != std::string::npos;
    return {named ? Outcome::kRejected : Outcome::kUnnamedError, m};
  }
  const std::string bad = plausible(*r);
  if (bad.empty()) return {Outcome::kAccepted, ""};
  return {Outcome::kAcceptedGarbage, bad};
}

bool IsRotation(const Eigen::Matrix3d& C) {
  return C.allFinite() && (C.transpose() * C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-2 &&
         C.determinant() > 0;
}

std::string LidarPlausible(const boreas::LidarScan& s) {
  if (s.points.empty()) return "no points";
  for (size_t i = 0; i < s.points.size(); ++i) {
    const auto& p = s.points[i];
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    if (!(r <= kMaxLidarRangeM)) return "point " + std::to_string(i) + " at range " + std::to_string(r) + " m";
    if (!(std::abs(p.t) <= 0.1f)) return "point " + std::to_string(i) + " time offset " + std::to_string(p.t) + " s";
    if (!(p.laser_id >= 0 && p.laser_id < 128 && p.laser_id == std::floor(p.laser_id)))
      return "point " + std::to_string(i) + " laser_id " + std::to_string(p.laser_id);
    if (!(p.intensity >= 0 && p.intensity <= 255))
      return "point " + std::to_string(i) + " intensity " + std::to_string(p.intensity);
  }
  return {};
}

std::string RadarPlausible(const boreas::RadarScan& s) {
  if (s.num_azimuths() != 400) return std::to_string(s.num_azimuths()) + " azimuths, a Navtech sweep has 400";
  for (int a = 0; a < s.num_azimuths(); ++a) {
    if (s.encoder[a] >= 5600) return "encoder " + std::to_string(s.encoder[a]) + " outside 0..5599";
    if (std::llabs(s.azimuth_times_us[a] - s.stamp_us) > 500000)
      return "azimuth " + std::to_string(a) + " time is more than 0.5 s from the stamp";
  }
  return {};
}

std::string RadiatePlausible(const boreas::RadarScan& s) {
  return s.num_azimuths() == 400 && s.num_bins == 576 ? "" : "not 400 x 576";
}

std::string PosesPlausible(const std::vector<boreas::PoseRecord>& poses) {
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    const Eigen::Vector3d t = p.T_enu_sensor.Translation();
    if (!(t.head<2>().cwiseAbs().maxCoeff() <= 1e7 && std::abs(t.z()) <= 1e4))
      return "row " + std::to_string(i) + " position out of the Earth's range";
    if (!IsRotation(p.T_enu_sensor.Rotation().Matrix())) return "row " + std::to_string(i) + " rotation";
    if (!(std::abs(p.roll_rad) <= 2 * M_PI && std::abs(p.pitch_rad) <= 2 * M_PI && std::abs(p.yaw_rad) <= 2 * M_PI))
      return "row " + std::to_string(i) + " angle beyond one turn";
    if (!(p.velocity_enu.norm() <= 100 && p.angular_velocity_sensor.cwiseAbs().maxCoeff() <= 10))
      return "row " + std::to_string(i) + " rates";
    if (i > 0) {
      const double dt = (p.t_us - poses[i - 1].t_us) * 1e-6;
      if (!(dt > 0)) return "row " + std::to_string(i) + " time not increasing";
      if (!((t - poses[i - 1].T_enu_sensor.Translation()).norm() <= 100 * dt))
        return "row " + std::to_string(i) + " jumps faster than 100 m/s";
    }
  }
  return {};
}

std::string CalibPlausible(const geometry::SE3& T) {
  if (!IsRotation(T.Rotation().Matrix())) return "not a rotation";
  if (!(T.Translation().norm() <= kMaxCalibTranslationM))
    return "sensor " + std::to_string(T.Translation().norm()) + " m from the vehicle";
  return {};
}

std::string ConfigPlausible(const runner::OdometryRunConfig& c) {
  if (Status s = runner::ValidateOdometryRunConfig(c); !s.ok()) return "accepted but invalid: " + s.error().message;
  return {};
}

std::string OdometryPlausible(const std::vector<eval::StampedPose>& poses) {
  for (size_t i = 0; i < poses.size(); ++i) {
    if (!IsRotation(poses[i].T_vi.Rotation().Matrix())) return "pose " + std::to_string(i) + " rotation";
    if (!(poses[i].T_vi.Translation().cwiseAbs().maxCoeff() <= 2e7)) return "pose " + std::to_string(i) + " translation";
    if (i > 0 && poses[i].t_us <= poses[i - 1].t_us) return "times not increasing";
  }
  return {};
}

std::string LocalizationPlausible(const std::vector<eval::LocalizationEstimate>& est) {
  for (size_t i = 0; i < est.size(); ++i) {
    const auto& e = est[i];
    if (!IsRotation(e.T_s1_s2.Rotation().Matrix())) return "estimate " + std::to_string(i) + " rotation";
    if (!(e.T_s1_s2.Translation().cwiseAbs().maxCoeff() <= 1e6)) return "estimate " + std::to_string(i) + " translation";
    if (e.information) {
      Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eig(*e.information);
      if (!(eig.eigenvalues()(0) > 0) || !e.information->isApprox(e.information->transpose(), 1e-6))
        return "estimate " + std::to_string(i) + " inverse covariance not positive definite";
    }
  }
  return {};
}

std::string MapPlausible(const map::PoseGraph& g) {
  for (map::VertexId id = 0; id < g.num_vertices(); ++id) {
    const auto& v = g.vertex(id);
    for (const auto& p : v.submap.points) {
      if (!(p.position.allFinite() && p.position.cast<double>().norm() <= kMaxSubmapExtentM))
        return "vertex " + std::to_string(id) + " has a point beyond 1e4 m";
      if (!p.normal.allFinite() || !(std::abs(p.dt_s) <= 3600.0) || !std::isfinite(p.score) ||
          !std::isfinite(p.intensity))
        return "vertex " + std::to_string(id) + " has a non-finite or implausible point field";
    }
  }
  for (const auto& e : g.edges()) {
    if (!IsRotation(e.T_to_from.Rotation().Matrix()) || !e.T_to_from.Translation().allFinite())
      return "edge transform";
    if (!(e.T_to_from.Translation().norm() <= kMaxSubmapExtentM)) return "edge longer than 1e4 m";
  }
  return {};
}

}  // namespace

Verdict ReadAndJudge(const CorpusFile& f) {
  switch (f.kind) {
    case FileKind::kLidarBin:
      return Judge(boreas::ReadLidarBin(f.path, CorpusLidarModel()), f, &LidarPlausible);
    case FileKind::kRadarPng:
      return Judge(boreas::ReadRadarPng(f.path, CorpusRadarModel()), f, &RadarPlausible);
    case FileKind::kRadiatePng:
      return Judge(radiate::ReadPolarScan(f.path, 1628184886518266), f, &RadiatePlausible);
    case FileKind::kPoseCsv: return Judge(boreas::ReadPoseCsv(f.path), f, &PosesPlausible);
    case FileKind::kCalib: return Judge(boreas::ReadTransform(f.path), f, &CalibPlausible);
    case FileKind::kYamlConfig:
      return Judge(runner::LoadOdometryConfig(sensors::Sensor::kLidar, f.path), f, &ConfigPlausible);
    case FileKind::kOdometryFile: return Judge(eval::ReadOdometryFile(f.path), f, &OdometryPlausible);
    case FileKind::kLocalization: return Judge(eval::ReadLocalizationFile(f.path), f, &LocalizationPlausible);
    case FileKind::kGraphTxt:
    case FileKind::kSubmap: return Judge(map::LoadMap(f.root), f, &MapPlausible);
  }
  return {Outcome::kUnnamedError, "unknown kind"};
}

}  // namespace whiteout::mutation
