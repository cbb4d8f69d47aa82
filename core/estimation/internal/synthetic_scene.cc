#include "core/estimation/internal/synthetic_scene.h"

#include <cmath>

#include "core/estimation/doppler.h"

namespace whiteout::estimation::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The two axes other than `axis`, in increasing order.
void OtherAxes(int axis, int* a, int* b) {
  *a = axis == 0 ? 1 : 0;
  *b = axis == 2 ? 1 : 2;
}

void AddBox(std::vector<Rect>* rects, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for (int axis = 0; axis < 3; ++axis) {
    int a, b;
    OtherAxes(axis, &a, &b);
    for (const double v : {lo[axis], hi[axis]}) {
      if (axis == 2 && v == lo[2]) continue;  // boxes stand on the floor
      rects->push_back({axis, v, Eigen::Vector2d(lo[a], lo[b]), Eigen::Vector2d(hi[a], hi[b])});
    }
  }
}

}  // namespace

SyntheticScene SyntheticScene::Yard() {
  SyntheticScene s;
  s.rects.push_back({2, 0.0, Eigen::Vector2d(-25, -18), Eigen::Vector2d(25, 18)});  // floor
  s.rects.push_back({0, -25.0, Eigen::Vector2d(-18, 0), Eigen::Vector2d(18, 6)});
  s.rects.push_back({0, 25.0, Eigen::Vector2d(-18, 0), Eigen::Vector2d(18, 6)});
  s.rects.push_back({1, -18.0, Eigen::Vector2d(-25, 0), Eigen::Vector2d(25, 6)});
  s.rects.push_back({1, 18.0, Eigen::Vector2d(-25, 0), Eigen::Vector2d(25, 6)});
  const double pillars[][4] = {{-12, 6, 1.0, 3.0}, {-4, -9, 1.5, 2.0}, {6, 8, 1.0, 4.0},
                               {14, -5, 2.0, 2.5}, {2, -14, 1.0, 3.0}, {-18, -10, 1.2, 5.0},
                               {19, 12, 1.0, 3.5}, {-7, 13, 2.5, 1.5}, {10, 1, 0.8, 3.0}};
  for (const auto& p : pillars) {
    AddBox(&s.rects, Eigen::Vector3d(p[0], p[1], 0.0),
           Eigen::Vector3d(p[0] + p[2], p[1] + 0.7 * p[2], p[3]));
  }
  return s;
}

double SyntheticScene::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                            Eigen::Vector3d* n) const {
  double best = -1.0;
  for (const Rect& r : rects) {
    if (std::abs(d[r.axis]) < 1e-12) continue;
    const double t = (r.value - o[r.axis]) / d[r.axis];
    if (t <= 1e-6 || (best > 0.0 && t >= best)) continue;
    int a, b;
    OtherAxes(r.axis, &a, &b);
    const double pa = o[a] + t * d[a], pb = o[b] + t * d[b];
    if (pa < r.lo[0] || pa > r.hi[0] || pb < r.lo[1] || pb > r.hi[1]) continue;
    best = t;
    if (n) {
      n->setZero();
      (*n)[r.axis] = d[r.axis] > 0 ? -1.0 : 1.0;
    }
  }
  return best;
}

std::vector<cloud::MapPoint> SyntheticScene::Sample(double spacing_m, double z_min_m,
                                                    double z_max_m) const {
  std::vector<cloud::MapPoint> out;
  for (const Rect& r : rects) {
    int a, b;
    OtherAxes(r.axis, &a, &b);
    for (double u = r.lo[0]; u <= r.hi[0] + 1e-9; u += spacing_m) {
      for (double v = r.lo[1]; v <= r.hi[1] + 1e-9; v += spacing_m) {
        Eigen::Vector3d p;
        p[r.axis] = r.value;
        p[a] = u;
        p[b] = v;
        if (p.z() < z_min_m || p.z() > z_max_m) continue;
        cloud::MapPoint m;
        m.position = p.cast<float>();
        m.normal.setZero();
        m.normal[r.axis] = 1.0f;
        m.score = 1.0f;
        out.push_back(m);
      }
    }
  }
  return out;
}

cloud::PointCloud SimulateLidar(const SyntheticScene& scene, const WnoaInterpolator& truth,
                                const SE3& T_rs, int64_t stamp_us, const LidarModel& model) {
  cloud::PointCloud scan;
  scan.stamp_us = stamp_us;
  const double stamp_s = scan.StampSeconds();
  for (int i = 0; i < model.num_azimuths; ++i) {
    const double f = (i + 0.5) / model.num_azimuths;
    const double dt = (f - 0.5) * model.sweep_s;
    const double az = 2.0 * kPi * f;
    for (int k = 0; k < model.num_beams; ++k) {
      const double dt_k = dt + k * model.beam_time_offset_s;
      const SE3 T_ks = truth.Pose(stamp_s + dt_k).Inverse() * T_rs;
      const double el =
          model.min_elevation_rad + (model.max_elevation_rad - model.min_elevation_rad) * k /
                                        std::max(1, model.num_beams - 1);
      const Eigen::Vector3d d_s(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
      Eigen::Vector3d n_k;
      const Eigen::Vector3d o_k = T_ks.Translation();
      const Eigen::Vector3d d_k = T_ks.Rotation() * d_s;
      const double range = scene.Cast(o_k, d_k, &n_k);
      if (range <= 0.5 || range > model.max_range_m) continue;
      cloud::CloudPoint p;
      p.position = (range * d_s).cast<float>();
      p.normal = (T_ks.Rotation().Inverse() * n_k).cast<float>();
      p.dt_s = dt_k;
      scan.points.push_back(p);
    }
  }
  return scan;
}

cloud::PointCloud SimulateRadar(const SyntheticScene& scene, const WnoaInterpolator& truth,
                                const SE3& T_rs, int64_t stamp_us, const RadarModel& model) {
  cloud::PointCloud scan;
  scan.stamp_us = stamp_us;
  const double stamp_s = scan.StampSeconds();
  const Matrix6d Ad_sr = T_rs.Inverse().Adjoint();
  for (int i = 0; i < model.num_azimuths; ++i) {
    const double f = (i + 0.5) / model.num_azimuths;
    const double dt = (f - 0.5) * model.period_s;
    const double az = 2.0 * kPi * f;
    const double t = stamp_s + dt;
    const SE3 T_ks = truth.Pose(t).Inverse() * T_rs;
    const Vector6d w = truth.Velocity(t);
    for (int k = 0; k < model.rays_per_azimuth; ++k) {
      const double a = az + (k + 0.5 - 0.5 * model.rays_per_azimuth) * (0.9 * kPi / 180.0) /
                                model.rays_per_azimuth;
      const Eigen::Vector3d d_s(std::cos(a), std::sin(a), 0.0);
      const double range = scene.Cast(T_ks.Translation(), T_ks.Rotation() * d_s, nullptr);
      if (range <= 2.0 || range > model.max_range_m) continue;
      const Eigen::Vector3d q_true = range * d_s;
      // The correction depends on q only through its direction, so this inverts it exactly.
      const Eigen::Vector3d dq =
          ComputeDopplerCorrection(q_true, Ad_sr, w, model.doppler_beta).dq_s;
      cloud::CloudPoint p;
      p.position = (q_true - dq).cast<float>();
      p.dt_s = dt;
      scan.points.push_back(p);
    }
  }
  return scan;
}

cloud::VoxelHashMap MakeMap(const std::vector<cloud::MapPoint>& points,
                            const cloud::VoxelHashMapConfig& config) {
  cloud::VoxelHashMap map(config);
  map.Reserve(points.size() / 4 + 16);
  for (const cloud::MapPoint& p : points) map.Add(p);
  return map;
}

}  // namespace whiteout::estimation::internal
