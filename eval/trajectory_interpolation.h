// Poses of a predicted trajectory at other times (the ground truth's), under a
// white-noise-on-acceleration (constant-velocity) prior, as the devkit's
// `interpolate_poses`: between two knots (T1, w1, t1), (T2, w2, t2) the local state
// gamma(tau) = Lambda(tau) [0; w1] + Omega(tau) [Log(T2 inv(T1)); J^-1 w2] and
// T(tau) = Exp(gamma_pose(tau)) T1 (core/estimation's WnoaInterpolator). Qc cancels
// from Lambda and Omega, so the result does not depend on it. Knot velocities come from finite differences in the Lie
// algebra of neighbouring poses (central where both neighbours exist); for a
// trajectory of constant body velocity the interpolation is exact.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "eval/stamped_pose.h"

namespace whiteout::eval {

// The devkit's WNOA power spectral density, diag(0.1, 1.0, 0.1, 0.01, 0.01, 0.1)
// (applanix frame: x right, y forward, z up).
geometry::Vector6d DevkitQcDiagonal();

// Body-centric velocities w_k (T_vi-dot = w^ T_vi) at every knot, [v; omega], from
// finite differences in the Lie algebra (central where both neighbours exist).
std::vector<geometry::Vector6d> FiniteDifferenceVelocities(std::span<const StampedPose> knots);

// The velocities minimising sum_k e_k^T Q_k^-1 e_k with the poses locked, where
// e_k = [Log(T_k+1 inv(T_k)) - dt w_k; J^-1 w_k+1 - w_k] (the WNOA prior). e_k is linear
// in the velocities, so this is one block-tridiagonal solve (the devkit's Gauss-Newton
// converges to the same point).
Result<std::vector<geometry::Vector6d>> SmoothedWnoaVelocities(
    std::span<const StampedPose> knots, const geometry::Vector6d& qc_diagonal);

enum class KnotVelocities { kSmoothed, kFiniteDifference };

struct InterpolationOptions {
  KnotVelocities velocities = KnotVelocities::kSmoothed;
  geometry::Vector6d qc_diagonal = DevkitQcDiagonal();
  // Queries this far outside the knots are extrapolated; further out is an error.
  double max_extrapolation_s = 1.0;
};

// One pose at query time t_us between knots a and b (a.t_us <= t_us <= b.t_us).
geometry::SE3 InterpolateWnoa(const StampedPose& a, const geometry::Vector6d& w_a,
                              const StampedPose& b, const geometry::Vector6d& w_b, int64_t t_us);

// T_vi at each query time. Knots must be strictly increasing in time (>= 2 of them, or
// 1 when every query hits it). A query at a knot's time returns that knot exactly.
// Queries up to max_extrapolation_s outside the knots are extrapolated with the end
// knot's velocity; further out is an error naming the query time.
Result<std::vector<geometry::SE3>> InterpolatePoses(std::span<const StampedPose> knots,
                                                     std::span<const int64_t> query_t_us,
                                                     const InterpolationOptions& options = {});

}  // namespace whiteout::eval
