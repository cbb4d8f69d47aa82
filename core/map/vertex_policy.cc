#include "core/map/vertex_policy.h"

#include <numbers>

namespace whiteout::map {

bool VertexPolicy::ShouldCreateVertex(const geometry::SE3& T_rk) const {
  // |t_rk| is the distance between the two frame origins whichever way T is spelled.
  if (T_rk.Translation().norm() > config_.max_translation_m) return true;
  const double angle_deg = T_rk.Rotation().Log().norm() * 180.0 / std::numbers::pi;
  return angle_deg > config_.max_rotation_deg;
}

}  // namespace whiteout::map
