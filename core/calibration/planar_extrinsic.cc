#include "core/calibration/planar_extrinsic.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace whiteout::calibration {

namespace {

// r = n^T (A (R(dyaw) b + t) - m) with A the rig pose and (t, dyaw) the correction.
struct PointToLine {
  PointToLine(const Eigen::Vector3d& rig, const Eigen::Vector2d& b, const Eigen::Vector2d& o, const MapLinePoint& m)
      : ax(rig.x()), ay(rig.y()), ca(std::cos(rig.z())), sa(std::sin(rig.z())), b(b), o(o), m(m.p), n(m.n) {}

  template <typename T>
  bool operator()(const T* d, const T* range_bias, T* residual) const {
    const T c = ceres::cos(d[2]), s = ceres::sin(d[2]);
    // The point moved along its ray by the range bias.
    const Eigen::Vector2d ray = (b - o).normalized();
    const T bx = b.x() + range_bias[0] * ray.x(), by = b.y() + range_bias[0] * ray.y();
    const T rx = c * bx - s * by + d[0];
    const T ry = s * bx + c * by + d[1];
    const T qx = ca * rx - sa * ry + ax, qy = sa * rx + ca * ry + ay;
    residual[0] = n.x() * (qx - m.x()) + n.y() * (qy - m.y());
    return true;
  }

  double ax, ay, ca, sa;
  Eigen::Vector2d b, o, m, n;
};

Eigen::Vector2d Place(const PlanarObservation& o, const Eigen::Vector2d& b, const double* d) {
  const double c = std::cos(d[2]), s = std::sin(d[2]);
  const Eigen::Vector2d r(c * b.x() - s * b.y() + d[0], s * b.x() + c * b.y() + d[1]);
  const double ca = std::cos(o.rig_pose.z()), sa = std::sin(o.rig_pose.z());
  return {ca * r.x() - sa * r.y() + o.rig_pose.x(), sa * r.x() + ca * r.y() + o.rig_pose.y()};
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

Result<PlanarExtrinsicEstimate> EstimatePlanarExtrinsic(std::span<const PlanarObservation> observations,
                                                        const PlanarLineMap& map,
                                                        const PlanarExtrinsicConfig& config) {
  if (observations.empty()) return Error{"planar extrinsic: no observations"};
  if (map.size() == 0) return Error{"planar extrinsic: the map has no line points"};
  if (config.max_distance_m.empty()) return Error{"planar extrinsic: no association gates"};
  double d[3] = {0.0, 0.0, 0.0};
  double range_bias[1] = {0.0};
  PlanarExtrinsicEstimate out;
  out.num_observations = observations.size();
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double> residuals;
  for (double gate : config.max_distance_m) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(po);
    problem->AddParameterBlock(d, 3);
    problem->AddParameterBlock(range_bias, 1);
    if (!config.estimate_range_bias) problem->SetParameterBlockConstant(range_bias);
    residuals.clear();
    size_t matched = 0;
    for (const PlanarObservation& o : observations) {
      const Eigen::Vector2d q = Place(o, o.point_rig, d);
      const MapLinePoint* m = map.Nearest(q, gate);
      if (!m) continue;
      const Eigen::Vector2d ray = q - Place(o, o.origin_rig, d);
      if (std::abs(ray.dot(m->n)) < config.min_ray_normal_cos * ray.norm()) continue;
      ++matched;
      auto* cost = new ceres::AutoDiffCostFunction<PointToLine, 1, 3, 1>(
          new PointToLine(o.rig_pose, o.point_rig, o.origin_rig, *m));
      problem->AddResidualBlock(cost, new ceres::CauchyLoss(config.cauchy_scale_m), d, range_bias);
    }
    out.num_matched = matched;
    if (matched < config.min_matches) {
      return Error{"planar extrinsic: only " + std::to_string(matched) + " of " +
                   std::to_string(observations.size()) + " observations lie within " + std::to_string(gate) +
                   " m of the map (need " + std::to_string(config.min_matches) + ")"};
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = config.max_solver_iterations;
    so.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem.get(), &summary);
    if (!summary.IsSolutionUsable()) return Error{"planar extrinsic: solver failed: " + summary.message};
    out.final_cost = summary.final_cost;
  }
  out.correction = Eigen::Vector3d(d[0], d[1], d[2]);
  out.range_bias_m = range_bias[0];

  // The residuals' robust spread, for the covariance's scale (Ceres' is for unit residuals).
  double cost = 0.0;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, nullptr);
  std::vector<double> abs_r;
  abs_r.reserve(residuals.size());
  for (double r : residuals) abs_r.push_back(std::abs(r));
  out.residual_sigma_m = 1.4826 * Median(abs_r);

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;  // a rank-deficient problem is reported, not pseudo-inverted
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{d, d}};
  if (!covariance.Compute(blocks, problem.get())) {
    out.observable = false;
    out.reason = "the covariance is rank deficient: some direction of (x, y, yaw) is not constrained by the drive";
    out.stddev = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    return out;
  }
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> cov;
  covariance.GetCovarianceBlock(d, d, cov.data());
  // Ceres evaluates the residuals as given (unit variance assumed): scale to their spread.
  out.covariance = cov * out.residual_sigma_m * out.residual_sigma_m;
  out.stddev = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.observable = true;
  const char* names[3] = {"x", "y", "yaw"};
  for (int k = 0; k < 3; ++k) {
    const double limit = k < 2 ? config.max_std_xy_m : config.max_std_yaw_rad;
    if (!(out.stddev(k) <= limit)) {
      out.observable = false;
      out.reason += std::string(out.reason.empty() ? "" : "; ") + names[k] + " not observable (std " +
                    std::to_string(k < 2 ? out.stddev(k) : out.stddev(k) * 180.0 / 3.14159265358979323846) +
                    (k < 2 ? " m" : " deg") + " above the limit)";
    }
  }
  return out;
}

}  // namespace whiteout::calibration
