// Teach/repeat vertex creation (paper, Sec. III-A): when the odometry estimate T_rk of the
// live robot frame r relative to the latest vertex k moves more than 10 m or turns more
// than 30 degrees, vertex k+1 is added with edge T_{k+1,k} = T_rk.
#pragma once

#include "core/geometry/se3.h"

namespace whiteout::map {

struct VertexPolicyConfig {
  double max_translation_m = 10.0;
  double max_rotation_deg = 30.0;
};

class VertexPolicy {
 public:
  explicit VertexPolicy(const VertexPolicyConfig& config = {}) : config_(config) {}

  // True once |translation of T_rk| > max_translation_m or its rotation angle
  // > max_rotation_deg (strictly greater, as the paper's "exceeds").
  bool ShouldCreateVertex(const geometry::SE3& T_rk) const;

  const VertexPolicyConfig& config() const { return config_; }

 private:
  VertexPolicyConfig config_;
};

}  // namespace whiteout::map
