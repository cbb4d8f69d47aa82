#include "apps/runner/odometry_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/cloud/voxel_hash_map.h"
#include "core/estimation/ct_icp.h"
#include "core/estimation/wnoa_trajectory.h"
#include "sensors/lidar/lidar_preprocess.h"
#include "sensors/radar/radar_detect.h"

namespace whiteout::runner {
namespace {

using estimation::TrajectoryState;
using geometry::SE3;

// Bootstrap fixed point: at most this many registrations, stopping once the translational
// velocity changes by less than kBootstrapSettled_mps (it settles in 3-4 on the simulator).
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr int kBootstrapMaxPasses = 10;
constexpr double kBootstrapSettled_mps = 0.01;
// Forward speeds the first registration also starts from, besides standing still.
constexpr double kBootstrapSpeedGuesses[] = {5.0, 10.0, 15.0, 20.0};
// Velocity dimensions whose Qc is below this fraction of the largest are ones the prior all
// but freezes (radar: vertical, roll, pitch at 1e-4 vs 10 forward, 0.03 lateral, 0.01 yaw).
constexpr double kFrozenQcRatio = 5e-4;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Feature extraction for one frame of either sensor.
class FeatureSource {
 public:
  FeatureSource(const sensors::Sequence& seq, const OdometryConfig& c)
      : seq_(seq), sensor_(c.sensor), lidar_(c.lidar), radar_(c.radar) {}

  Result<cloud::PointCloud> Frame(size_t index) {
    if (sensor_ == sensors::Sensor::kLidar) {
      auto scan = seq_.Lidar(index);
      if (!scan.ok()) return scan.error();
      auto out = lidar_.Process(*scan);
      if (!out.ok()) return Error{seq_.Name() + " lidar frame " + std::to_string(index) + ": " +
                                  out.error().message};
      return out;
    }
    auto scan = seq_.Radar(index);
    if (!scan.ok()) return scan.error();
    auto out = radar_.Detect(*scan);
    if (!out.ok()) return Error{seq_.Name() + " radar frame " + std::to_string(index) + ": " +
                                out.error().message};
    return out;
  }

 private:
  const sensors::Sequence& seq_;
  sensors::Sensor sensor_;
  lidar::LidarPreprocessor lidar_;
  radar::RadarDetector radar_;
};

void AddToMap(const cloud::PointCloud& undistorted_k, cloud::VoxelHashMap* map) {
  for (const auto& p : undistorted_k.points) {
    cloud::MapPoint m;
    m.position = p.position;
    m.normal = p.normal;
    m.score = p.score;
    map->Add(m);
  }
}

cloud::PointCloud RigidlyTransformed(const cloud::PointCloud& scan, const SE3& T) {
  cloud::PointCloud out = scan;
  const Eigen::Matrix3f C = T.Rotation().Matrix().cast<float>();
  const Eigen::Vector3f t = T.Translation().cast<float>();
  for (auto& p : out.points) {
    p.position = C * p.position + t;
    p.normal = C * p.normal;
  }
  return out;
}

}  // namespace

SE3 ApplanixFromVehicle() {
  Eigen::Matrix3d C;
  C << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return SE3(geometry::SO3::FromMatrix(C), Eigen::Vector3d::Zero());
}

Result<SE3> RobotFromSensor(const sensors::Sequence& seq, sensors::Sensor sensor) {
  const auto& calib = seq.Calibration();
  const SE3 T_vehicle_lidar = ApplanixFromVehicle().Inverse() * calib.T_applanix_lidar;
  if (sensor == sensors::Sensor::kLidar) return T_vehicle_lidar;
  if (!calib.has_radar_lidar)
    return Error{seq.Name() + ": calib/T_radar_lidar.txt is needed for radar odometry"};
  return T_vehicle_lidar * calib.T_radar_lidar.Inverse();
}

Result<OdometryRun> RunOdometry(const sensors::Sequence& seq, const OdometryConfig& config,
                                size_t first, size_t count,
                                const std::function<void(const OdometryProgress&)>& progress,
                                const OdometryObserver& observer) {
  const Status valid = ValidateOdometryConfig(config);
  if (!valid.ok()) return valid.error();
  const auto stamps = seq.FrameTimes(config.sensor);
  if (first >= stamps.size())
    return Error{seq.Name() + ": no " +
                 std::string(config.sensor == sensors::Sensor::kLidar ? "lidar" : "radar") +
                 " frames from index " + std::to_string(first)};
  const size_t end = count == 0 ? stamps.size() : std::min(stamps.size(), first + count);

  auto T_rs = RobotFromSensor(seq, config.sensor);
  if (!T_rs.ok()) return T_rs.error();
  OdometryRun run;
  run.T_rs = *T_rs;

  const double beta = config.ct_icp.doppler ? config.ct_icp.doppler_beta : 0.0;
  cloud::VoxelHashMap map({config.map.voxel_size_m, config.map.max_points_per_voxel,
                           config.map.min_point_spacing_m});
  // The bootstrap searches as far as CT-ICP's initial gate (lidar 3 m, radar 5 m): the
  // first displacement is unknown and can exceed the running map's one-voxel reach (a
  // 10 Hz lidar at 13 m/s moves 1.3 m between sweeps).
  const double boot_voxel_m =
      std::max(config.map.voxel_size_m, config.ct_icp.initial_gates.max_pairing_dist_m);
  cloud::VoxelHashMap boot_map(
      {boot_voxel_m,
       static_cast<int>(std::ceil(config.map.max_points_per_voxel *
                                  std::pow(boot_voxel_m / config.map.voxel_size_m, 2))),
       config.map.min_point_spacing_m});
  estimation::CtIcp icp(config.ct_icp);
  estimation::CtIcpConfig weak_prior = config.ct_icp;
  weak_prior.qc_diag *= 1e6;
  weak_prior.doppler = false;  // its velocity is meaningless while every point sits at the stamp
  weak_prior.first_num_steps = std::max(weak_prior.first_num_steps, 10);  // wide gates longer
  estimation::CtIcp bootstrap_icp(weak_prior);
  FeatureSource features(seq, config);

  TrajectoryState previous;
  TrajectoryState last_inserted;  // the state of the last scan added to the map
  cloud::PointCloud first_scan;
  for (size_t i = first; i < end; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    auto scan = features.Frame(i);
    if (!scan.ok()) return scan.error();
    run.seconds_preprocess += Seconds(t0);
    if (!config.motion_compensation)
      for (auto& p : scan->points) p.dt_s = 0.0;

    OdometryFrame frame;
    frame.stamp_us = stamps[i];
    frame.num_features = scan->size();
    const double t_s = scan->StampSeconds();

    if (i == first) {
      // The first scan defines the odometry frame; its motion is unknown until the
      // second frame, which re-inserts it undistorted (below).
      previous.t_s = t_s;
      first_scan = std::move(*scan);
      AddToMap(RigidlyTransformed(first_scan, run.T_rs), &map);
      AddToMap(RigidlyTransformed(first_scan, run.T_rs), &boot_map);
      frame.T_r0 = SE3();
      run.frames.push_back(frame);
      if (observer) {
        if (Status st = observer(frame, RigidlyTransformed(first_scan, run.T_rs)); !st.ok())
          return st.error();
      }
      if (progress) progress({i - first + 1, end - first});
      continue;
    }

    t0 = std::chrono::steady_clock::now();
    const double dt = t_s - previous.t_s;
    TrajectoryState guess;
    guess.t_s = t_s;
    guess.T_rk = SE3::Exp(dt * previous.w) * previous.T_rk;
    guess.w = previous.w;
    estimation::CtIcpProblem problem{&*scan, run.T_rs, previous, guess, &map};
    if (i == first + 1) {
      // Bootstrapping: the first state's velocity is unknown, and the motion prior would
      // hold the second state to the guess of zero. Fixed point on a constant velocity v:
      // undistort both scans with v, register the second rigidly against the first (prior
      // switched off), take v from the pose found, and repeat until v settles; then CT-ICP
      // proper runs with the prior from there.
      // The second scan must be undistorted too: registered raw, its sweep (v * 0.25 s
      // across the scan at the radar's 4 Hz) pulls the pose short (600 m into the simulated
      // 2021-08-05 drive: 6.4 m/s raw, 9.7-9.9 undistorted, true 10.5).
      TrajectoryState second = guess;
      for (int pass = 0; pass < kBootstrapMaxPasses; ++pass) {
        cloud::PointCloud rigid =
            pass == 0 ? *scan
                      : estimation::UndistortToRobotFrame(
                            *scan, run.T_rs, estimation::WnoaInterpolator(previous, second), beta);
        for (auto& p : rigid.points) p.dt_s = 0.0;
        estimation::CtIcpProblem rigid_problem = problem;
        rigid_problem.scan = &rigid;
        rigid_problem.map = &boot_map;
        if (pass > 0) rigid_problem.T_rs = SE3();  // already in the robot frame
        rigid_problem.initial = second;
        auto solved = bootstrap_icp.Run(rigid_problem);
        if (pass == 0) {
          // From a standing guess, repetitive streets (facades, pilasters, tree rows) can
          // pull the first registration a period backwards (the 2021-09-02 drive entering
          // the 2021-08-05 window at 13 m/s started at -7 m/s). Also start at forward
          // speeds, and keep the solution most points agree with under the running gates.
          size_t best_matched = 0;
          if (solved.ok()) {
            auto lin = bootstrap_icp.Linearize(rigid_problem, solved->state, config.ct_icp.gates);
            if (lin.ok()) best_matched = lin->num_matched;
          }
          for (double speed_mps : kBootstrapSpeedGuesses) {
            estimation::Vector6d twist = estimation::Vector6d::Zero();
            twist[0] = speed_mps;
            rigid_problem.initial.T_rk =
                SE3::Exp(dt * estimation::VarpiFromRobotTwist(twist)) * previous.T_rk;
            auto alt = bootstrap_icp.Run(rigid_problem);
            if (!alt.ok()) continue;
            auto lin = bootstrap_icp.Linearize(rigid_problem, alt->state, config.ct_icp.gates);
            if (lin.ok() && lin->num_matched > best_matched) {
              best_matched = lin->num_matched;
              solved = std::move(alt);
            }
          }
        }
        if (!solved.ok()) break;
        const Eigen::Matrix<double, 6, 1> w_old = second.w;
        second = solved->state;
        second.w = (second.T_rk * previous.T_rk.Inverse()).Log() / dt;
        // Velocities the prior all but freezes (radar: vertical, roll, pitch) would
        // keep whatever the bootstrap gives them for the whole run: they start at zero.
        for (int d = 0; d < 6; ++d)
          if (config.ct_icp.qc_diag[d] < kFrozenQcRatio * config.ct_icp.qc_diag.maxCoeff())
            second.w[d] = 0.0;
        previous.w = second.w;
        const cloud::PointCloud first_undistorted = estimation::UndistortToReference(
            first_scan, run.T_rs, estimation::WnoaInterpolator(previous, second), beta);
        map.Clear();
        AddToMap(first_undistorted, &map);
        boot_map.Clear();
        AddToMap(first_undistorted, &boot_map);
        problem.previous = previous;
        problem.initial = second;
        if (pass > 0 && (second.w - w_old).head<3>().norm() < kBootstrapSettled_mps) break;
      }
    }
    auto result = icp.Run(problem);
    run.seconds_icp += Seconds(t0);

    TrajectoryState current = guess;
    if (result.ok()) {
      current = result->state;
      frame.covariance = result->pose_covariance;
      frame.iterations = result->iterations;
      frame.matched_fraction = result->matched_fraction;
      frame.registered = true;
    } else {
      ++run.num_failed;  // keep going on the motion prior
    }
    frame.T_r0 = current.T_rk;
    frame.twist = estimation::RobotTwistFromVarpi(current.w);
    run.frames.push_back(frame);
    if (observer) {
      const cloud::PointCloud scan_r = estimation::UndistortToRobotFrame(
          *scan, run.T_rs, estimation::WnoaInterpolator(previous, current), beta);
      if (Status st = observer(frame, scan_r); !st.ok()) return st.error();
    }

    t0 = std::chrono::steady_clock::now();
    const SE3 T_last_current = last_inserted.T_rk * current.T_rk.Inverse();
    if (T_last_current.Translation().norm() >= config.map.min_insert_distance_m ||
        T_last_current.Rotation().Log().norm() * kRadToDeg >= config.map.min_insert_rotation_deg) {
      AddToMap(estimation::UndistortToReference(
                   *scan, run.T_rs, estimation::WnoaInterpolator(previous, current), beta),
               &map);
      last_inserted = current;
    }
    map.RemoveFarPoints(current.T_rk.Inverse().Translation(), config.map.max_distance_m);
    run.seconds_map += Seconds(t0);
    previous = current;
    if (progress) progress({i - first + 1, end - first});
  }
  return run;
}

std::vector<eval::StampedPose> ToDevkitPoses(const OdometryRun& run, sensors::Sensor sensor) {
  // Lidar (SE3): T_applanix_0 = T_applanix_vehicle T_r0. Radar (SE2): T_radar_0 = T_sr T_r0.
  const SE3 T_v_r =
      sensor == sensors::Sensor::kLidar ? ApplanixFromVehicle() : run.T_rs.Inverse();
  std::vector<eval::StampedPose> out;
  out.reserve(run.frames.size());
  for (const auto& f : run.frames) out.push_back({f.stamp_us, T_v_r * f.T_r0});
  return out;
}

}  // namespace whiteout::runner
