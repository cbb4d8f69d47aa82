// A relative transform with its uncertainty, and first-order covariance propagation on SE(3).
//
// Convention (the same as core/geometry and core/estimation's ICP): left perturbations,
// xi = [rho; phi] (translation first). A transform T_ab with mean T and covariance S means
//   T_ab = Exp(xi) * T,  xi ~ N(0, S).
// Under it, for independent T_ab and T_bc:
//   T_ac = T_ab T_bc,  S_ac = S_ab + Ad(T_ab) S_bc Ad(T_ab)^T   (first order)
//   T_ba = T_ab^-1,    S_ba = Ad(T_ba) S_ab Ad(T_ba)^T          (exact for a Gaussian xi)
#pragma once

#include <string>

#include "core/base/result.h"
#include "core/geometry/se3.h"

namespace whiteout::map {

struct UncertainTransform {
  geometry::SE3 T;
  geometry::Matrix6d covariance = geometry::Matrix6d::Zero();
};

// T_ac from T_ab (first) and T_bc (second), assumed independent.
UncertainTransform Compose(const UncertainTransform& T_ab, const UncertainTransform& T_bc);

// T_ba from T_ab.
UncertainTransform Invert(const UncertainTransform& T_ab);

// An error (without a file name; callers prefix theirs) unless every entry is finite, the
// matrix is symmetric and positive semidefinite, each to a tolerance relative to its scale.
Status CheckCovariance(const geometry::Matrix6d& covariance);

// An error unless the translation and rotation of T are finite.
Status CheckTransform(const geometry::SE3& T);

}  // namespace whiteout::map
