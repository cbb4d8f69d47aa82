// Registration of one scan against another (`whiteout register`): rigid Gauss-Newton over
// nearest-neighbour pairs with a robust loss, coarse to fine over a schedule of pairing
// distances. Two costs over the same features (points with PCA normals):
//  - point-to-plane: r = n_t^T (q - T p);
//  - plane-to-plane GICP (Segal et al. 2009): each point is a flat Gaussian, covariance
//    eps along its normal and 1 across it, and r^2 = e^T (C_t + R C_s R^T)^-1 e, scaled by
//    2 eps so that r is in metres (it equals the point-to-plane distance when the two
//    normals agree) and one loss scale serves both costs.
// Independent of RunIcp (core/estimation/icp.h), which odometry and localization use.
#pragma once

#include <vector>

#include "core/base/result.h"
#include "core/cloud/point_cloud.h"
#include "core/estimation/robust_loss.h"
#include "core/geometry/se3.h"

namespace whiteout::estimation {

enum class RegistrationCost { kPointToPlane, kPlaneToPlane };

struct ScanRegistrationConfig {
  RegistrationCost cost = RegistrationCost::kPointToPlane;
  // Pairing distance of each coarse-to-fine level, metres, non-increasing.
  std::vector<double> max_pairing_dist_m = {1.0, 0.5};
  int max_iterations_per_level = 30;
  // The last level ends when a step moves the pose by less than both (a tenth of what
  // registration is accurate to on real lidar pairs, 6 mm / 0.06 deg: the steps after that
  // change no figure); earlier levels, whose answer the next one refines, at
  // coarse_convergence_factor times these.
  double converged_trans_m = 5e-4;
  double converged_rot_deg = 5e-3;
  double coarse_convergence_factor = 10.0;
  RobustLoss loss = RobustLoss::Cauchy(0.1);
  // GICP: the covariance of a point across its surface is 1, along its normal this.
  // 1e-3 is Segal et al.'s value.
  double plane_epsilon = 1e-3;
  // Levels before the last pair every this-th source point only: they bring the pose
  // within the last level's pairing distance, which then uses every point. >= 1.
  int coarse_source_stride = 1;
  // Pairs kept while they provably stay the tree's: each search also finds the second
  // nearest target point (within the pairing distance plus this margin), and while a source
  // point has moved less than half the gap between the two since, its nearest is the same
  // (and with no target point within distance + margin, none pairs while it moved less than
  // the margin). The same pairs as searching every iteration; 0: search every iteration.
  double pair_reuse_margin_m = 0.05;
  int num_threads = 1;
  size_t min_matched_points = 10;
};

struct ScanRegistrationResult {
  geometry::SE3 T_ts;  // maps source points into the target frame
  int iterations = 0;  // over all levels
  size_t num_searches = 0;  // k-d tree searches over all levels (kept pairs not counted)
  bool converged = false;  // at the last level
  size_t num_source = 0;
  size_t num_matched = 0;  // last iteration
  double rmse_m = 0.0;     // of matched point-to-point distances, last iteration
};

// Source and target points must carry unit normals (zero-normal points are skipped).
Result<ScanRegistrationResult> RegisterScans(const ScanRegistrationConfig& config,
                                             const cloud::PointCloud& source,
                                             const cloud::PointCloud& target,
                                             const geometry::SE3& T_ts_init);

}  // namespace whiteout::estimation
