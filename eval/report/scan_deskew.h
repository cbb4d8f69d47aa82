// A live scan as the pipeline sees it, for the report's scan-on-submap plot: each point moved
// from where the sensor was when it measured it to the sensor frame at the scan's stamp
// (motion compensation), and radar ranges freed of their Doppler shift. The motion is the
// drive's recorded velocity at the stamp (the applanix record), held over the sweep.
#pragma once

#include <Eigen/Core>

#include <span>
#include <vector>

#include "sensors/boreas/pose.h"

namespace whiteout::eval::report {

struct TimedPoint {
  Eigen::Vector3d q_s;  // as measured, sensor frame at its own time
  double dt_s = 0.0;    // its time minus the scan's stamp
};

// doppler_beta: 0 for lidar; the radar's Doppler constant (0.049 s for the Boreas Navtech,
// estimation::CtIcpConfig::Radar()) for radar targets.
std::vector<Eigen::Vector3d> DeskewScan(std::span<const TimedPoint> points,
                                        const boreas::PoseRecord& at_stamp, double doppler_beta);

}  // namespace whiteout::eval::report
