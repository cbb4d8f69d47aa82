// The KITTI-style odometry drift metric exactly as the Boreas devkit computes it
// (pyboreas `calc_sequence_errors` / `get_stats`): segments of 100..800 m of path
// length along the ground truth, one starting every 10 frames (SE(3)) or 4 frames
// (SE(2)); for a segment (first, last)
//   E = (T_gt[last] inv(T_gt[first])) inv(T_pred[last] inv(T_pred[first])),
//   t_err = |translation(E)| / length,  r_err = arccos((trace(C_E) - 1) / 2) / length.
// SE(2) zeroes z, roll and pitch of Log(E) before measuring.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"

namespace whiteout::eval {

enum class OdometryDim { kSE2 = 2, kSE3 = 3 };

inline constexpr std::array<double, 8> kSegmentLengths_m = {100, 200, 300, 400,
                                                            500, 600, 700, 800};

// Frames between segment starts: 10 for SE(3) (lidar, 10 Hz), 4 for SE(2) (radar, 4 Hz).
size_t SegmentStepFrames(OdometryDim dim);

// Path length along the positions of inv(T_vi), starting at 0.
std::vector<double> TrajectoryDistances_m(std::span<const geometry::SE3> T_vi);

// First index i >= first with dist[i] > dist[first] + length_m, or -1 (as the devkit).
long LastFrameFromSegmentLength(std::span<const double> dist_m, size_t first, double length_m);

// The error transform of one segment, E = T_gt,last,first inv(T_pred,last,first),
// already reduced to SE(2) when dim is kSE2.
geometry::SE3 SegmentErrorTransform(const geometry::SE3& T_gt_first, const geometry::SE3& T_gt_last,
                                    const geometry::SE3& T_pred_first,
                                    const geometry::SE3& T_pred_last, OdometryDim dim);

struct SegmentError {
  size_t first_frame = 0;
  size_t last_frame = 0;
  double length_m = 0;
  double t_err = 0;            // |translation(E)| / length (a fraction, not %)
  double r_err_rad_per_m = 0;  // rotation angle of E / length
};

// Every segment of both trajectories (index-aligned, same size).
std::vector<SegmentError> ComputeSegmentErrors(std::span<const geometry::SE3> T_vi_gt,
                                               std::span<const geometry::SE3> T_vi_pred,
                                               OdometryDim dim);

struct OdometryError {
  double t_err_percent = 0;    // mean over segments
  double r_err_deg_per_m = 0;  // mean over segments (the devkit's unit)
  size_t num_segments = 0;
  // Means per segment length (kSegmentLengths_m); 0 where a length has no segment.
  std::array<double, 8> t_err_percent_by_length{};
  std::array<double, 8> r_err_deg_per_m_by_length{};
  std::array<size_t, 8> segments_by_length{};

  double r_err_deg_per_100m() const { return 100.0 * r_err_deg_per_m; }
};

// Means over segments; an error when there is none (a path shorter than 100 m).
Result<OdometryError> SummarizeSegmentErrors(std::span<const SegmentError> segments);

// ComputeSegmentErrors + SummarizeSegmentErrors; sizes must match.
Result<OdometryError> EvaluateOdometry(std::span<const geometry::SE3> T_vi_gt,
                                       std::span<const geometry::SE3> T_vi_pred, OdometryDim dim);

}  // namespace whiteout::eval
