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

// Body-centric velocities w_k (T_vi-dot = w^ T_vi) at every knot, [v; omega].
std::vector<geometry::Vector6d> FiniteDifferenceVelocities(std::span<const StampedPose> knots);

// One pose at query time t_us between knots a and b (a.t_us <= t_us <= b.t_us).
geometry::SE3 InterpolateWnoa(const StampedPose& a, const geometry::Vector6d& w_a,
                              const StampedPose& b, const geometry::Vector6d& w_b, int64_t t_us);

// T_vi at each query time. Knots must be strictly increasing in time (>= 2 of them, or
// 1 when every query hits it). A query at a knot's time returns that knot exactly.
// Queries up to max_extrapolation_s outside the knots are extrapolated with the end
// knot's velocity; further out is an error naming the query time.
Result<std::vector<geometry::SE3>> InterpolatePoses(std::span<const StampedPose> knots,
                                                     std::span<const int64_t> query_t_us,
                                                     double max_extrapolation_s = 1.0);

}  // namespace whiteout::eval
