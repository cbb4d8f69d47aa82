// Derivatives of J(xi) v and J(xi)^-1 v with respect to xi (v held fixed), where J is the
// SE(3) left Jacobian. Both are power series in CurlyHat(xi); the derivative is summed
// by Horner's rule, so it is exact to double precision for |phi| well below 2*pi.
#pragma once

#include "core/geometry/se3.h"

namespace whiteout::estimation::internal {

// d/dxi [J(xi) v]
geometry::Matrix6d LeftJacobianTimesVectorDerivative(const geometry::Vector6d& xi,
                                                     const geometry::Vector6d& v);
// d/dxi [J(xi)^-1 v]
geometry::Matrix6d LeftJacobianInverseTimesVectorDerivative(const geometry::Vector6d& xi,
                                                            const geometry::Vector6d& v);

}  // namespace whiteout::estimation::internal
