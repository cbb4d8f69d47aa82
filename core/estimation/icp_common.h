// What CT-ICP and rigid ICP share: the residual type, association gates and convergence.
#pragma once

#include <array>
#include <cstddef>

#include "core/estimation/robust_loss.h"

namespace whiteout::estimation {

enum class IcpResidual {
  kPointToPlane,  // information s n n^T + floor I (lidar)
  kPointToPoint,  // information point_to_point_info * I (radar)
};

struct AssociationGates {
  double max_pairing_dist_m = 1.0;  // nearest-neighbour distance
  double max_planar_dist_m = 0.3;   // |n^T (p - q)|, point-to-plane only
};

// Stop once the mean per-step change of the estimated pose over the last
// averaging_num_steps steps is below both thresholds.
struct Convergence {
  double trans_m = 0.01;
  double rot_deg = 0.1;
  int averaging_num_steps = 5;
};

// Pose dimensions [x, y, z, roll-ish, pitch-ish, yaw-ish] = [rho; phi] that stay free when
// motion is restricted to the plane: x, y and rotation about z.
constexpr std::array<bool, 6> kPlanarPoseDims = {true, true, false, false, false, true};

}  // namespace whiteout::estimation
