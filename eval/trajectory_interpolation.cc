#include "eval/trajectory_interpolation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "core/estimation/wnoa_trajectory.h"
#include "eval/internal/block_tridiagonal.h"

namespace whiteout::eval {
namespace {

using geometry::SE3;
using geometry::Vector6d;

double Seconds(int64_t dt_us) { return static_cast<double>(dt_us) * 1e-6; }

// Body velocity that carries T_from to T_to in dt_s: Log(T_to inv(T_from)) / dt.
Vector6d Difference(const StampedPose& from, const StampedPose& to) {
  return (to.T_vi * from.T_vi.Inverse()).Log() / Seconds(to.t_us - from.t_us);
}

}  // namespace

Vector6d DevkitQcDiagonal() { return (Vector6d() << 0.1, 1.0, 0.1, 0.01, 0.01, 0.1).finished(); }

std::vector<Vector6d> FiniteDifferenceVelocities(std::span<const StampedPose> knots) {
  const size_t n = knots.size();
  std::vector<Vector6d> w(n, Vector6d::Zero());
  if (n < 2) return w;
  w[0] = Difference(knots[0], knots[1]);
  w[n - 1] = Difference(knots[n - 2], knots[n - 1]);
  for (size_t k = 1; k + 1 < n; ++k) {
    // Second-order accurate for uneven spacing: weight each side by the other's span.
    const double dt_prev = Seconds(knots[k].t_us - knots[k - 1].t_us);
    const double dt_next = Seconds(knots[k + 1].t_us - knots[k].t_us);
    w[k] = (dt_next * Difference(knots[k - 1], knots[k]) +
            dt_prev * Difference(knots[k], knots[k + 1])) /
           (dt_prev + dt_next);
  }
  return w;
}

Result<std::vector<Vector6d>> SmoothedWnoaVelocities(std::span<const StampedPose> knots,
                                                     const Vector6d& qc_diagonal) {
  const size_t n = knots.size();
  if (n < 2) return std::vector<Vector6d>(n, Vector6d::Zero());
  if ((qc_diagonal.array() <= 0.0).any()) return Error{"Qc must be positive"};
  using internal::Matrix6;
  std::vector<Matrix6> D(n, Matrix6::Zero()), U(n - 1);
  std::vector<Vector6d> rhs(n, Vector6d::Zero());
  const geometry::Matrix6d Qc = qc_diagonal.asDiagonal();
  Eigen::Matrix<double, 12, 6> A, B;
  for (size_t k = 0; k + 1 < n; ++k) {
    const double dt = Seconds(knots[k + 1].t_us - knots[k].t_us);
    const Vector6d xi = (knots[k + 1].T_vi * knots[k].T_vi.Inverse()).Log();
    // e = c + A w_k + B w_k+1, c = [xi; 0].
    A << -dt * Matrix6::Identity(), -Matrix6::Identity();
    B << Matrix6::Zero(), SE3::LeftJacobianInverse(xi);
    const estimation::Matrix12d W = estimation::WnoaInformation(Qc, dt);
    const Eigen::Matrix<double, 6, 12> AtW = A.transpose() * W;
    const Eigen::Matrix<double, 6, 12> BtW = B.transpose() * W;
    D[k] += AtW * A;
    D[k + 1] += BtW * B;
    U[k] = AtW * B;
    // Only the top half of c is non-zero.
    rhs[k] -= AtW.leftCols<6>() * xi;
    rhs[k + 1] -= BtW.leftCols<6>() * xi;
  }
  auto w = internal::SolveBlockTridiagonal(D, U, rhs);
  if (!w.ok()) return Error{"WNOA velocity smoothing: " + w.error().message};
  return std::move(*w);
}

SE3 InterpolateWnoa(const StampedPose& a, const Vector6d& w_a, const StampedPose& b,
                    const Vector6d& w_b, int64_t t_us) {
  if (t_us == a.t_us) return a.T_vi;
  if (t_us == b.t_us) return b.T_vi;
  // Times relative to the first knot: Unix seconds as doubles would lose microseconds.
  const estimation::WnoaInterpolator gp({0.0, a.T_vi, w_a}, {Seconds(b.t_us - a.t_us), b.T_vi, w_b});
  return gp.Pose(Seconds(t_us - a.t_us));
}

Result<std::vector<SE3>> InterpolatePoses(std::span<const StampedPose> knots,
                                          std::span<const int64_t> query_t_us,
                                          const InterpolationOptions& options) {
  const double max_extrapolation_s = options.max_extrapolation_s;
  if (knots.empty()) return Error{"no poses to interpolate"};
  for (size_t k = 1; k < knots.size(); ++k) {
    if (knots[k].t_us <= knots[k - 1].t_us) {
      return Error{fmt::format("pose times not increasing at index {} ({} after {})", k,
                               knots[k].t_us, knots[k - 1].t_us)};
    }
  }
  std::vector<Vector6d> w;
  if (options.velocities == KnotVelocities::kSmoothed) {
    auto smoothed = SmoothedWnoaVelocities(knots, options.qc_diagonal);
    if (!smoothed.ok()) return smoothed.error();
    w = std::move(*smoothed);
  } else {
    w = FiniteDifferenceVelocities(knots);
  }
  const auto max_extra_us = static_cast<int64_t>(max_extrapolation_s * 1e6);
  const auto before = [](const StampedPose& p, int64_t t) { return p.t_us < t; };

  std::vector<SE3> out;
  out.reserve(query_t_us.size());
  for (const int64_t t : query_t_us) {
    const auto it = std::lower_bound(knots.begin(), knots.end(), t, before);
    if (it != knots.end() && it->t_us == t) {
      out.push_back(it->T_vi);
      continue;
    }
    if (knots.size() < 2) {
      return Error{fmt::format("time {} us: a single pose (at {} us) cannot be interpolated", t,
                               knots.front().t_us)};
    }
    if (it == knots.begin() || it == knots.end()) {
      const size_t k = it == knots.begin() ? 0 : knots.size() - 1;
      const int64_t dt_us = t - knots[k].t_us;
      if (std::abs(dt_us) > max_extra_us) {
        return Error{fmt::format(
            "time {} us lies {:.3f} s outside the poses ({} .. {} us); at most {:.3f} s of "
            "extrapolation is allowed",
            t, std::abs(Seconds(dt_us)), knots.front().t_us, knots.back().t_us,
            max_extrapolation_s)};
      }
      // The GP mean outside its knots is constant-velocity extrapolation.
      const size_t a = k == 0 ? 0 : k - 1;
      out.push_back(InterpolateWnoa(knots[a], w[a], knots[a + 1], w[a + 1], t));
      continue;
    }
    const size_t b = static_cast<size_t>(it - knots.begin());
    out.push_back(InterpolateWnoa(knots[b - 1], w[b - 1], knots[b], w[b], t));
  }
  return out;
}

}  // namespace whiteout::eval
