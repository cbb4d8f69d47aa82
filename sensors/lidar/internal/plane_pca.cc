#include "sensors/lidar/internal/plane_pca.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace whiteout::lidar::internal {

PlaneFit FitPlane(const NeighbourMoments& m) {
  PlaneFit fit;
  if (m.count < 3) return fit;
  const double inv = 1.0 / m.count;
  const double mx = double(m.sx) * inv, my = double(m.sy) * inv, mz = double(m.sz) * inv;
  Eigen::Matrix3d c;
  c(0, 0) = double(m.sxx) * inv - mx * mx;
  c(0, 1) = c(1, 0) = double(m.sxy) * inv - mx * my;
  c(0, 2) = c(2, 0) = double(m.sxz) * inv - mx * mz;
  c(1, 1) = double(m.syy) * inv - my * my;
  c(1, 2) = c(2, 1) = double(m.syz) * inv - my * mz;
  c(2, 2) = double(m.szz) * inv - mz * mz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c);  // eigenvalues ascending
  const Eigen::Vector3d l = es.eigenvalues();
  if (!(l(2) > 0.0)) return fit;
  const double lmin = std::max(l(0), 0.0);
  fit.score = static_cast<float>(1.0 - lmin / l(2));
  fit.spread = static_cast<float>(std::max(l(1), 0.0) / l(2));
  fit.normal = es.eigenvectors().col(0).cast<float>().normalized();
  return fit;
}

}  // namespace whiteout::lidar::internal
