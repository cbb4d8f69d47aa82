// Lidar or radar odometry over a whole sequence (real folder or simulator): each frame
// is preprocessed by sensors/, registered by CT-ICP against a running map in the
// odometry frame, motion-compensated and added to the map.
//
// Frames: the robot frame r is the vehicle frame (x forward, y left, z up) at the
// applanix origin, so the radar's planar-motion prior and its Qc (forward x) mean what
// the paper means. The odometry frame is r at the first frame.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "apps/runner/odometry_config.h"
#include "core/base/result.h"
#include "core/cloud/point_cloud.h"
#include "core/geometry/se3.h"
#include "eval/stamped_pose.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

// T_applanix_vehicle: vehicle x (forward) is applanix +y, vehicle y (left) is applanix -x.
geometry::SE3 ApplanixFromVehicle();
// Sensor -> robot (vehicle) extrinsic of the sequence's lidar or radar.
Result<geometry::SE3> RobotFromSensor(const sensors::Sequence& seq, sensors::Sensor sensor);

struct OdometryFrame {
  int64_t stamp_us = 0;
  geometry::SE3 T_r0;        // odometry frame expressed in the robot frame at stamp_us
  geometry::Vector6d twist = geometry::Vector6d::Zero();  // robot body twist [v; omega] in r
  geometry::Matrix6d covariance = geometry::Matrix6d::Identity();
  int iterations = 0;
  size_t num_features = 0;
  double matched_fraction = 0.0;
  bool registered = false;  // false for the first frame and for frames ICP could not solve
};

struct OdometryRun {
  std::vector<OdometryFrame> frames;
  size_t num_failed = 0;  // frames kept on the motion prior because ICP failed
  geometry::SE3 T_rs;     // the extrinsic used
  double seconds_preprocess = 0.0, seconds_icp = 0.0, seconds_map = 0.0;
};

struct OdometryProgress {
  size_t done = 0, total = 0;
};

// Called after each frame with its estimate and its features motion-compensated into the
// robot frame at the frame's stamp (teach and repeat build on it); an error stops the run.
using OdometryObserver =
    std::function<Status(const OdometryFrame& frame, const cloud::PointCloud& scan_r)>;

// Runs frames [first, first + count) of the sequence's sensor (count 0: to the end).
// An Error names the frame that could not be read; ICP failures are counted, not fatal.
Result<OdometryRun> RunOdometry(const sensors::Sequence& seq, const OdometryConfig& config,
                                size_t first = 0, size_t count = 0,
                                const std::function<void(const OdometryProgress&)>& progress = {},
                                const OdometryObserver& observer = {});

// The devkit's prediction convention: T_vi for SE(3) lidar (v = applanix frame) and
// T_radar_i for SE(2) radar (as the 2D ground truth, which is the inverted radar poses).
std::vector<eval::StampedPose> ToDevkitPoses(const OdometryRun& run, sensors::Sensor sensor);

}  // namespace whiteout::runner
