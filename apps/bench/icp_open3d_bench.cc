// Rigid point-to-plane ICP: whiteout (core/estimation RunIcp over a voxel hash map) against
// Open3D's registration_icp (TransformationEstimationPointToPlane, KD-tree), on the same
// synthetic static scan pairs (16 x 1024 lidar, ~16k points each, 1-1.5 m and a few degrees
// apart), same target normals, same start, same 1.0 m correspondence distance. Times include
// building the search structure (hash map / KD-tree).
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/cloud/voxel_hash_map.h"
#include "core/estimation/icp.h"
#include "core/estimation/internal/synthetic_scene.h"

namespace {

using namespace whiteout;
using Clock = std::chrono::steady_clock;
using geometry::SE3;
using geometry::Vector6d;

struct Pair {
  cloud::PointCloud source, target;
  SE3 T_ts, init;
};

cloud::PointCloud StaticScan(const estimation::internal::SyntheticScene& yard, const SE3& T_ks) {
  estimation::TrajectoryState a, b;
  a.t_s = 1.0;
  a.T_rk = T_ks.Inverse();
  b = a;
  b.t_s = 1.1;
  return estimation::internal::SimulateLidar(yard, estimation::WnoaInterpolator(a, b), SE3(),
                                             1'050'000, {});
}

struct Score {
  double ms = 0.0, trans = 0.0, rot_deg = 0.0, iters = 0.0;
};

void Accumulate(Score* s, double ms, const SE3& T, const SE3& truth, double iters) {
  const Vector6d e = (T * truth.Inverse()).Log();
  s->ms += ms;
  s->trans += e.head<3>().norm();
  s->rot_deg += e.tail<3>().norm() * 180.0 / 3.14159265358979323846;
  s->iters += iters;
}

}  // namespace

int main() {
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  const auto yard = estimation::internal::SyntheticScene::Yard();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pair> pairs;
  for (int i = 0; i < 8; ++i) {
    const SE3 T_kA(geometry::SO3::RotZ(0.3 * u(rng)), Eigen::Vector3d(6 * u(rng), 5 * u(rng), 1.8));
    const SE3 T_AB = SE3::Exp((Vector6d() << 1.2 + 0.3 * u(rng), 0.2 * u(rng), 0.02 * u(rng),
                               0.005 * u(rng), 0.005 * u(rng), 0.05 * u(rng))
                                  .finished());
    Pair p;
    p.target = StaticScan(yard, T_kA);
    p.source = StaticScan(yard, T_kA * T_AB);
    p.T_ts = T_AB;
    // Start from the truth perturbed by ~0.3 m / 1.5 deg (an odometry-quality guess).
    p.init = SE3::Exp((Vector6d() << 0.3 * u(rng), 0.3 * u(rng), 0.05 * u(rng), 0.005 * u(rng),
                       0.005 * u(rng), 0.026 * u(rng))
                          .finished()) *
             T_AB;
    pairs.push_back(std::move(p));
  }

  Score ours, o3d;
  size_t points = 0;
  for (const Pair& p : pairs) {
    points += p.source.size();
    std::vector<Eigen::Vector3d> src;
    for (const auto& q : p.source.points) src.push_back(q.position.cast<double>());

    {  // whiteout
      const auto t0 = Clock::now();
      cloud::VoxelHashMap map({1.0, 64, 0.0});
      map.Reserve(p.target.size() / 4);
      for (const auto& q : p.target.points) {
        cloud::MapPoint m;
        m.position = q.position;
        m.normal = q.normal;
        map.Add(m);
      }
      estimation::IcpConfig cfg;
      cfg.gates = {1.0, 1.0};
      cfg.convergence = {1e-5, 1e-4, 3};
      const auto r = estimation::RunIcp(cfg, src, map, p.init);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      if (!r.ok()) {
        std::printf("whiteout ICP failed: %s\n", r.error().message.c_str());
        return 1;
      }
      Accumulate(&ours, ms, r->T_ts, p.T_ts, r->iterations);
    }
    {  // Open3D
      open3d::geometry::PointCloud s, t;
      s.points_ = src;
      for (const auto& q : p.target.points) {
        t.points_.push_back(q.position.cast<double>());
        t.normals_.push_back(q.normal.cast<double>());
      }
      const auto t0 = Clock::now();
      const auto r = open3d::pipelines::registration::RegistrationICP(
          s, t, 1.0, p.init.Matrix(),
          open3d::pipelines::registration::TransformationEstimationPointToPlane(),
          open3d::pipelines::registration::ICPConvergenceCriteria(1e-6, 1e-6, 50));
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      Accumulate(&o3d, ms, SE3::FromMatrix(r.transformation_), p.T_ts, -1.0);
    }
  }
  const double n = static_cast<double>(pairs.size());
  std::printf("rigid point-to-plane ICP, %zu pairs, %.0f source points each\n", pairs.size(),
              static_cast<double>(points) / n);
  std::printf(
      "  whiteout RunIcp        %7.1f ms/pair  trans err %.5f m  rot err %.4f deg  (%.1f "
      "iterations)\n",
      ours.ms / n, ours.trans / n, ours.rot_deg / n, ours.iters / n);
  std::printf("  Open3D registration_icp %7.1f ms/pair  trans err %.5f m  rot err %.4f deg\n",
              o3d.ms / n, o3d.trans / n, o3d.rot_deg / n);
  return 0;
}
