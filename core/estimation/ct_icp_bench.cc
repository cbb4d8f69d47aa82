// CT-ICP throughput on synthetic feature scans (the yard of internal/synthetic_scene.h):
// lidar sweeps (16 beams x 1024 azimuths, ~15k points, 10 Hz, 15 m/s) and radar scans
// (400 azimuths x 5 targets, ~2k points, 4 Hz, 10 m/s, Doppler on), each solved against a
// map of the yard from a constant-velocity guess. Prints steps per second and accuracy.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include "core/estimation/ct_icp.h"
#include "core/estimation/internal/synthetic_scene.h"

namespace whiteout::estimation {
namespace {

using Clock = std::chrono::steady_clock;

Vector6d Twist(double vx, double wz) {
  return (Vector6d() << vx, 0.0, 0.0, 0.0, 0.0, wz).finished();
}

std::vector<TrajectoryState> Drive(double t0, double dt, int n, double x0, double y0, double speed,
                                   double yaw_rate) {
  std::vector<TrajectoryState> out(n);
  out[0].t_s = t0;
  out[0].T_rk = SE3(geometry::SO3::RotZ(0.05), Eigen::Vector3d(x0, y0, 0.0)).Inverse();
  out[0].w = VarpiFromRobotTwist(Twist(speed, yaw_rate));
  for (int i = 1; i < n; ++i) {
    out[i].t_s = t0 + i * dt;
    // Gentle speed and yaw-rate changes, as in traffic.
    out[i].w =
        VarpiFromRobotTwist(Twist(speed + 0.5 * std::sin(0.7 * i), yaw_rate * std::cos(0.3 * i)));
    out[i].T_rk = SE3::Exp(0.5 * dt * (out[i - 1].w + out[i].w)) * out[i - 1].T_rk;
  }
  return out;
}

struct Stats {
  double seconds = 0.0, cpu_seconds = 0.0, pose_err = 0.0, vel_err = 0.0, iters = 0.0, points = 0.0;
  int steps = 0, failures = 0;
};

Stats RunSequence(const CtIcpConfig& cfg, const std::vector<TrajectoryState>& truth,
                  const std::vector<cloud::PointCloud>& scans, const SE3& T_rs,
                  const cloud::VoxelHashMap& map, int repeats) {
  Stats s;
  CtIcp icp(cfg);
  for (int rep = 0; rep < repeats; ++rep) {
    for (size_t i = 1; i < truth.size(); ++i) {
      TrajectoryState guess = truth[i - 1];
      guess.T_rk = SE3::Exp((truth[i].t_s - truth[i - 1].t_s) * truth[i - 1].w) * truth[i - 1].T_rk;
      const auto t0 = Clock::now();
      const std::clock_t c0 = std::clock();
      const auto r = icp.Run({&scans[i], T_rs, truth[i - 1], guess, &map});
      s.cpu_seconds += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      s.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      ++s.steps;
      if (!r.ok()) {
        ++s.failures;
        continue;
      }
      s.pose_err += (r->state.T_rk * truth[i].T_rk.Inverse()).Log().head<3>().norm();
      s.vel_err += (r->state.w - truth[i].w).head<3>().norm();
      s.iters += r->iterations;
      s.points += static_cast<double>(scans[i].size());
    }
  }
  return s;
}

void Print(const char* name, const Stats& s) {
  const double ok = std::max(1, s.steps - s.failures);
  std::printf(
      "%-26s %6.1f steps/s  (%.1f ms/step wall, %.1f ms CPU, %.0f points, "
      "%.1f iterations, pose err %.4f m, vel err %.3f m/s, %d failures of %d)\n",
      name, s.steps / s.seconds, 1e3 * s.seconds / s.steps, 1e3 * s.cpu_seconds / s.steps,
      s.points / ok, s.iters / ok, s.pose_err / ok, s.vel_err / ok, s.failures, s.steps);
}

}  // namespace
}  // namespace whiteout::estimation

int main() {
  using namespace whiteout;
  using namespace whiteout::estimation;
  const auto yard = internal::SyntheticScene::Yard();

  for (const double beam_dt : {0.0, 2e-6}) {  // Lidar: beams of a column share a time, or not.
    const SE3 T_rs(geometry::SO3(), Eigen::Vector3d(0.2, 0.0, 1.8));
    const auto truth = Drive(1'600'000'000.0, 0.1, 16, -14.0, -3.0, 15.0, 0.15);
    internal::LidarModel lidar;
    lidar.beam_time_offset_s = beam_dt;
    std::vector<cloud::PointCloud> scans;
    for (size_t i = 0; i < truth.size(); ++i) {
      const TrajectoryState& prev = truth[i == 0 ? 0 : i - 1];
      TrajectoryState p0 = prev;
      if (i == 0) p0.t_s -= 0.1;
      scans.push_back(internal::SimulateLidar(yard, WnoaInterpolator(p0, truth[i]), T_rs,
                                              static_cast<int64_t>(truth[i].t_s * 1e6 + 0.5),
                                              lidar));
    }
    cloud::VoxelHashMap map({1.0, 20, 0.0});
    for (const auto& p : yard.Sample(0.25)) map.Add(p);
    Print(beam_dt == 0.0 ? "CT-ICP lidar (16/time)" : "CT-ICP lidar (1/time)",
          RunSequence(CtIcpConfig::Lidar(), truth, scans, T_rs, map, 3));
  }
  {  // Radar.
    const SE3 T_rs(geometry::SO3(), Eigen::Vector3d(0.3, 0.0, 1.0));
    const auto truth = Drive(1'600'000'000.0, 0.25, 10, -14.0, 2.0, 10.0, 0.1);
    internal::RadarModel model;
    model.rays_per_azimuth = 5;
    std::vector<cloud::PointCloud> scans;
    for (size_t i = 0; i < truth.size(); ++i) {
      TrajectoryState p0 = truth[i == 0 ? 0 : i - 1];
      if (i == 0) p0.t_s -= 0.25;
      scans.push_back(internal::SimulateRadar(yard, WnoaInterpolator(p0, truth[i]), T_rs,
                                              static_cast<int64_t>(truth[i].t_s * 1e6 + 0.5),
                                              model));
    }
    cloud::VoxelHashMap map({5.0, 64, 1.0});  // the paper's 1.0 m radar map voxel
    for (const auto& p : yard.Sample(0.2, 0.9, 1.1)) map.Add(p);
    Print("CT-ICP radar (Doppler)", RunSequence(CtIcpConfig::Radar(), truth, scans, T_rs, map, 5));
    CtIcpConfig no_doppler = CtIcpConfig::Radar();
    no_doppler.doppler = false;
    Print("CT-ICP radar (no Doppler)", RunSequence(no_doppler, truth, scans, T_rs, map, 5));
  }
  return 0;
}
