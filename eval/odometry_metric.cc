#include "eval/odometry_metric.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace whiteout::eval {

using geometry::SE3;
using geometry::Vector6d;

size_t SegmentStepFrames(OdometryDim dim) { return dim == OdometryDim::kSE3 ? 10 : 4; }

std::vector<double> TrajectoryDistances_m(std::span<const SE3> T_vi) {
  std::vector<double> dist;
  dist.reserve(T_vi.size());
  if (T_vi.empty()) return dist;
  dist.push_back(0.0);
  Eigen::Vector3d prev = T_vi[0].Inverse().Translation();
  for (size_t i = 1; i < T_vi.size(); ++i) {
    const Eigen::Vector3d p = T_vi[i].Inverse().Translation();
    dist.push_back(dist.back() + (p - prev).norm());
    prev = p;
  }
  return dist;
}

long LastFrameFromSegmentLength(std::span<const double> dist_m, size_t first, double length_m) {
  if (first >= dist_m.size()) return -1;
  // dist is non-decreasing, so the first element strictly above the target is upper_bound.
  const auto it = std::upper_bound(dist_m.begin() + static_cast<long>(first), dist_m.end(),
                                   dist_m[first] + length_m);
  return it == dist_m.end() ? -1 : static_cast<long>(it - dist_m.begin());
}

SE3 SegmentErrorTransform(const SE3& T_gt_first, const SE3& T_gt_last, const SE3& T_pred_first,
                          const SE3& T_pred_last, OdometryDim dim) {
  const SE3 delta_gt = T_gt_last * T_gt_first.Inverse();
  const SE3 delta_pred = T_pred_last * T_pred_first.Inverse();
  SE3 E = delta_gt * delta_pred.Inverse();
  if (dim == OdometryDim::kSE2) {
    Vector6d xi = E.Log();
    xi.segment<3>(2).setZero();  // rho_z, phi_x, phi_y
    E = SE3::Exp(xi);
  }
  return E;
}

std::vector<SegmentError> ComputeSegmentErrors(std::span<const SE3> T_vi_gt,
                                               std::span<const SE3> T_vi_pred, OdometryDim dim) {
  std::vector<SegmentError> out;
  const size_t n = std::min(T_vi_gt.size(), T_vi_pred.size());
  const std::vector<double> dist = TrajectoryDistances_m(T_vi_gt.first(n));
  const size_t step = SegmentStepFrames(dim);
  for (size_t first = 0; first < n; first += step) {
    for (const double length : kSegmentLengths_m) {
      const long last = LastFrameFromSegmentLength(dist, first, length);
      if (last < 0) continue;
      const auto l = static_cast<size_t>(last);
      const SE3 E = SegmentErrorTransform(T_vi_gt[first], T_vi_gt[l], T_vi_pred[first],
                                          T_vi_pred[l], dim);
      const double cos_angle = 0.5 * (E.Rotation().Matrix().trace() - 1.0);
      const double angle = std::acos(std::clamp(cos_angle, -1.0, 1.0));
      out.push_back({first, l, length, E.Translation().norm() / length, angle / length});
    }
  }
  return out;
}

Result<OdometryError> SummarizeSegmentErrors(std::span<const SegmentError> segments) {
  if (segments.empty()) {
    return Error{"no odometry segment: the ground-truth path is shorter than 100 m"};
  }
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  OdometryError r;
  double t_sum = 0, r_sum = 0;
  std::array<double, 8> t_len{}, r_len{};
  for (const auto& s : segments) {
    t_sum += s.t_err;
    r_sum += s.r_err_rad_per_m;
    const auto j = static_cast<size_t>(
        std::find(kSegmentLengths_m.begin(), kSegmentLengths_m.end(), s.length_m) -
        kSegmentLengths_m.begin());
    if (j >= kSegmentLengths_m.size()) continue;
    t_len[j] += s.t_err;
    r_len[j] += s.r_err_rad_per_m;
    ++r.segments_by_length[j];
  }
  r.num_segments = segments.size();
  r.t_err_percent = 100.0 * t_sum / static_cast<double>(segments.size());
  r.r_err_deg_per_m = kDegPerRad * r_sum / static_cast<double>(segments.size());
  for (size_t j = 0; j < kSegmentLengths_m.size(); ++j) {
    if (r.segments_by_length[j] == 0) continue;
    const auto c = static_cast<double>(r.segments_by_length[j]);
    r.t_err_percent_by_length[j] = 100.0 * t_len[j] / c;
    r.r_err_deg_per_m_by_length[j] = kDegPerRad * r_len[j] / c;
  }
  // Never report inf or nan as a score: it means an input escaped the readers' checks.
  if (!std::isfinite(r.t_err_percent) || !std::isfinite(r.r_err_deg_per_m))
    return Error{"the odometry drift is not finite"};
  return r;
}

Result<OdometryError> EvaluateOdometry(std::span<const SE3> T_vi_gt,
                                       std::span<const SE3> T_vi_pred, OdometryDim dim) {
  if (T_vi_gt.size() != T_vi_pred.size()) {
    return Error{fmt::format("{} ground-truth poses but {} predicted poses", T_vi_gt.size(),
                             T_vi_pred.size())};
  }
  const std::vector<SegmentError> segments = ComputeSegmentErrors(T_vi_gt, T_vi_pred, dim);
  return SummarizeSegmentErrors(segments);
}

}  // namespace whiteout::eval
