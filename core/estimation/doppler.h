// Doppler correction of a radar target (Burnett et al. 2022, "Doppler-Compensated ICP"):
//   dq = beta a a^T D q^odot Ad(T_sr) w(t_j),
// with a = q / |q| and w the body velocity (varpi) of the prior. D q^odot Ad(T_sr) w is the
// apparent velocity of a static point q in the sensor frame, so dq moves q along its
// ray by beta times its radial velocity. The corrected point is q + dq.
// A sensor consistent with this model reports q_meas = q_true - dq(q_true): driving forward,
// targets ahead appear farther and targets behind nearer, both by beta * speed. dq depends on
// q only through its direction, so q_meas + dq(q_meas) = q_true exactly.
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace whiteout::estimation {

struct DopplerCorrection {
  Eigen::Vector3d dq_s = Eigen::Vector3d::Zero();  // metres, sensor frame
  Eigen::Matrix<double, 3, 6> ddq_dw = Eigen::Matrix<double, 3, 6>::Zero();
};

// q_s: the measured point in the sensor frame; Ad_sr: Adjoint of T_sr (robot -> sensor);
// w: varpi at the point's time; beta: Doppler constant (0.049 for the Boreas Navtech).
inline DopplerCorrection ComputeDopplerCorrection(const Eigen::Vector3d& q_s,
                                                  const geometry::Matrix6d& Ad_sr,
                                                  const geometry::Vector6d& w, double beta) {
  DopplerCorrection out;
  const double range = q_s.norm();
  if (range < 1e-9) return out;
  const Eigen::Vector3d a = q_s / range;
  // a^T q^odot = [a^T, -a^T q^] = [a^T, 0] (a^T (q x v) = 0 for a along q): the radial
  // velocity needs only the top three rows of Ad(T_sr).
  const Eigen::Matrix<double, 1, 6> radial = a.transpose() * Ad_sr.topRows<3>();
  out.ddq_dw = (beta * a) * radial;
  out.dq_s = out.ddq_dw * w;
  return out;
}

}  // namespace whiteout::estimation
