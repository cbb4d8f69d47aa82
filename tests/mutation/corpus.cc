#include "tests/mutation/corpus.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/base/atomic_file.h"
#include "core/map/map_io.h"
#include "core/map/pose_graph.h"
#include "eval/localization_file.h"
#include "eval/odometry_file.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/boreas/radar_png.h"

namespace whiteout::mutation {

namespace fs = std::filesystem;
using geometry::SE3;
using geometry::SO3;

const char* KindName(FileKind kind) {
  switch (kind) {
    case FileKind::kLidarBin: return "lidar bin";
    case FileKind::kRadarPng: return "radar PNG (Boreas)";
    case FileKind::kRadiatePng: return "radar PNG (RADIATE)";
    case FileKind::kPoseCsv: return "pose CSV";
    case FileKind::kCalib: return "calib transform";
    case FileKind::kYamlConfig: return "YAML config";
    case FileKind::kOdometryFile: return "odometry prediction";
    case FileKind::kLocalization: return "localization file";
    case FileKind::kGraphTxt: return "map graph.txt";
    case FileKind::kSubmap: return "map submap";
  }
  return "?";
}

std::vector<FileKind> AllKinds() {
  return {FileKind::kLidarBin,     FileKind::kRadarPng,     FileKind::kRadiatePng,
          FileKind::kPoseCsv,      FileKind::kCalib,        FileKind::kYamlConfig,
          FileKind::kOdometryFile, FileKind::kLocalization, FileKind::kGraphTxt,
          FileKind::kSubmap};
}

bool IsText(FileKind kind) {
  switch (kind) {
    case FileKind::kPoseCsv:
    case FileKind::kCalib:
    case FileKind::kYamlConfig:
    case FileKind::kOdometryFile:
    case FileKind::kLocalization:
    case FileKind::kGraphTxt: return true;
    default: return false;
  }
}

namespace {

constexpr int64_t kStampUs = 1628184886518266;  // a real Boreas lidar stamp

// A car-like drive: 8 m/s along a gentle curve, 10 Hz.
SE3 DrivePose(int i) {
  const double s = 0.8 * i, yaw = 0.5 + 0.002 * i;
  return SE3(SO3::RotZ(yaw), Eigen::Vector3d(623425.5 + s * std::cos(yaw),
                                             4848821.0 + s * std::sin(yaw), 153.8));
}

constexpr char kYaml[] = R"(# odometry configuration
lidar_preprocess:
  max_range_m: 100.0
  voxel_size_m: 0.3
  neighbour_radius_m: 1.0
  min_neighbours: 6
  max_points: 20000
ct_icp:
  residual: point_to_plane
  qc_diag: [1.0, 1.0, 1.0, 0.1, 0.1, 0.1]
  max_iterations: 15
  loss: cauchy
  loss_k: 0.2
  planar_motion: false
map:
  voxel_size_m: 1.0
  min_point_spacing_m: 0.3
  max_points_per_voxel: 20
  max_distance_m: 100.0
odometry:
  motion_compensation: true
)";

}  // namespace

sensors::LidarModel CorpusLidarModel() { return sensors::AlphaPrimeLidarModel(); }

sensors::RadarModel CorpusRadarModel() {
  sensors::RadarModel m = sensors::BoreasRadarModelByDate(kStampUs);
  m.num_bins = 120;
  m.source = "the mutation corpus' declared radar";
  return m;
}

Result<std::vector<CorpusFile>> WriteCorpus(const fs::path& dir) {
  std::vector<CorpusFile> out;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto add = [&](FileKind k, const fs::path& p, const fs::path& root) {
    out.push_back({k, p, root.empty() ? p : root});
  };

  {  // lidar: 300 points within 40 m, 128 lasers, +-50 ms around the stamp
    boreas::LidarScan scan;
    scan.stamp_us = kStampUs;
    for (int i = 0; i < 300; ++i) {
      boreas::LidarPoint p;
      p.x = 40.0f * u(rng);
      p.y = 40.0f * u(rng);
      p.z = 2.0f * u(rng);
      p.intensity = 50.0f + 40.0f * u(rng);
      p.laser_id = static_cast<float>(i % 128);
      p.t = 0.05f * (static_cast<float>(i) / 150.0f - 1.0f);
      scan.points.push_back(p);
    }
    auto p = boreas::WriteLidarBin(scan, dir / "lidar");
    if (!p) return p.error();
    add(FileKind::kLidarBin, *p, {});
  }
  {  // Boreas radar: 400 azimuths x 120 bins
    boreas::RadarScan scan;
    scan.stamp_us = kStampUs;
    scan.num_bins = CorpusRadarModel().num_bins;
    for (int a = 0; a < 400; ++a) {
      scan.azimuth_times_us.push_back(kStampUs + (a - 199) * 625);
      scan.encoder.push_back(static_cast<uint16_t>(a * 14));
      scan.azimuths_rad.push_back(a * 14 / 5600.0 * 2 * M_PI);
      scan.valid.push_back(255);
      for (int b = 0; b < scan.num_bins; ++b)
        scan.power.push_back(static_cast<uint8_t>((a * 7 + b * 13) % 97 + (b == 60 ? 150 : 0)));
    }
    auto p = boreas::WriteRadarPng(scan, dir / "radar");
    if (!p) return p.error();
    add(FileKind::kRadarPng, *p, {});
  }
  {  // RADIATE radar: 576 range rows x 400 azimuth columns, 8-bit
    cv::Mat img(576, 400, CV_8UC1);
    for (int r = 0; r < img.rows; ++r)
      for (int c = 0; c < img.cols; ++c) img.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 3 + c) % 61);
    fs::create_directories(dir / "radiate");
    const fs::path p = dir / "radiate" / "000001.png";
    if (!cv::imwrite(p.string(), img)) return Error{p.string() + ": cannot write"};
    add(FileKind::kRadiatePng, p, {});
  }
  {  // ground truth: 30 rows at 10 Hz
    std::vector<boreas::PoseRecord> poses;
    for (int i = 0; i < 30; ++i) {
      const Eigen::Vector3d v = (DrivePose(i + 1).Translation() - DrivePose(i).Translation()) / 0.1;
      poses.push_back(boreas::PoseRecordFromTransform(kStampUs + 100000 * i, DrivePose(i), v,
                                                      Eigen::Vector3d(0, 0, 0.02)));
    }
    const fs::path p = dir / "applanix" / "lidar_poses.csv";
    if (Status s = boreas::WritePoseCsv(poses, p); !s) return s.error();
    add(FileKind::kPoseCsv, p, {});
  }
  {  // extrinsic
    const fs::path p = dir / "calib" / "T_applanix_lidar.txt";
    const SE3 T(SO3::RotZ(M_PI / 2), Eigen::Vector3d(0.0, 0.0, 0.31));
    if (Status s = boreas::WriteTransform(T, p); !s) return s.error();
    add(FileKind::kCalib, p, {});
  }
  {
    const fs::path p = dir / "config.yaml";
    if (Status s = WriteFileAtomically(p, kYaml); !s) return s.error();
    add(FileKind::kYamlConfig, p, {});
  }
  {  // odometry predictions, T_vi of the drive
    std::vector<eval::StampedPose> poses;
    for (int i = 0; i < 20; ++i)
      poses.push_back({kStampUs + 100000 * i, (DrivePose(0).Inverse() * DrivePose(i)).Inverse()});
    const fs::path p = dir / "odometry" / "boreas-2021-08-05-13-34.txt";
    if (Status s = eval::WriteOdometryFile(p, poses); !s) return s.error();
    add(FileKind::kOdometryFile, p, {});
  }
  {  // localization estimates with inverse covariances
    std::vector<eval::LocalizationEstimate> est;
    for (int i = 0; i < 10; ++i) {
      eval::LocalizationEstimate e;
      e.t_test_us = kStampUs + 100000 * i;
      e.t_ref_us = kStampUs - 5000000 + 100000 * i;
      e.T_s1_s2 = SE3::Exp((geometry::Vector6d() << 0.3, -0.1 * i, 0.02, 0.001, -0.002, 0.01 * i)
                               .finished());
      geometry::Matrix6d info = geometry::Matrix6d::Identity() * (1000.0 + i);
      info(0, 1) = info(1, 0) = 12.5;
      e.information = info;
      est.push_back(e);
    }
    const fs::path p = dir / "localization" / "boreas-2021-09-02-11-42.txt";
    if (Status s = eval::WriteLocalizationFile(p, est); !s) return s.error();
    add(FileKind::kLocalization, p, {});
  }
  {  // a map of three vertices with 40-point submaps
    map::PoseGraph g;
    g.SetSensor({"lidar", SE3(SO3::RotZ(0.1), Eigen::Vector3d(0.5, 0, 1.8))});
    for (int v = 0; v < 3; ++v) {
      cloud::PointCloud c;
      c.stamp_us = kStampUs + 1000000 * v;
      for (int i = 0; i < 40; ++i) {
        cloud::CloudPoint p;
        p.position = Eigen::Vector3f(20.0f * u(rng), 20.0f * u(rng), u(rng));
        p.normal = Eigen::Vector3f(0, 0, 1);
        p.score = 0.8f;
        p.intensity = 0.5f;
        p.dt_s = 0.01 * u(rng);
        c.points.push_back(p);
      }
      g.AddVertex(map::kTeachRun, c.stamp_us, std::move(c));
      if (v == 0) continue;
      map::Edge e;
      e.from = static_cast<map::VertexId>(v - 1);
      e.to = static_cast<map::VertexId>(v);
      e.T_to_from = DrivePose(10 * v).Inverse() * DrivePose(10 * (v - 1));
      geometry::Vector6d d;
      d << 0.01, 0.004, 0.002, 1e-5, 1e-5, 4e-5;
      e.covariance = d.asDiagonal();
      if (Status s = g.AddEdge(e); !s) return s.error();
    }
    const fs::path m = dir / "map";
    if (Status s = map::SaveMap(g, m); !s) return s.error();
    add(FileKind::kGraphTxt, m / map::kGraphFileName, m);
    add(FileKind::kSubmap, m / map::SubmapRelativePath(1), m);
  }
  return out;
}

}  // namespace whiteout::mutation
