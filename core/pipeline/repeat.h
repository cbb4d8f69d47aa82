// Repeat (paper, Sec. III-A), one scan at a time: odometry over a new drive, and each live
// scan localized against the spatially closest map vertex m with the pose prior
//   T_rm_check = T_r,r'  T_r'm'  T_m'm
// (r' the last localized scan, m' its map vertex; covariances compounded), by rigid ICP
// (localizer.h). Every scan gets an explicit status: localized, or not and why.
//
//   auto repeat = pipeline::Repeat::Create(OdometryConfig::Lidar(),
//                                          LocalizationConfig::LidarToLidar(),
//                                          std::move(map), {"lidar", T_robot_lidar});
//   for each scan:  auto f = repeat->Push(std::move(features));
//                   if (f->localization.localized()) use f->localization.T_rm ...
#pragma once

#include <memory>

#include "core/base/result.h"
#include "core/cloud/point_cloud.h"
#include "core/map/pose_graph.h"
#include "core/map/uncertain_transform.h"
#include "core/pipeline/localizer.h"
#include "core/pipeline/odometry.h"
#include "core/pipeline/odometry_since.h"

namespace whiteout::pipeline {

struct RepeatFrame {
  OdometryEstimate odometry;
  Localization localization;
};

class Repeat {
 public:
  // `map` must carry its sensor (teach sets it) and a teach run; `live` names the live sensor
  // with its extrinsic (also the odometry's). The drive is assumed to start near the map's
  // first vertex (within config.initial_sigma_m).
  static Result<Repeat> Create(const OdometryConfig& odometry, const LocalizationConfig& config,
                               map::PoseGraph map, const map::MapSensor& live);

  // Odometry on the scan (its errors leave the state unchanged), then localization.
  Result<RepeatFrame> Push(cloud::PointCloud features);

  const map::PoseGraph& map() const { return *map_; }
  const Odometry& odometry() const { return odometry_; }
  size_t num_localized() const { return num_localized_; }
  // True while the repeat searches for the map: before the first localization, and after
  // LocalizationConfig::lost_after_s without one.
  bool searching(int64_t stamp_us) const;
  double localization_seconds() const { return localization_s_; }

 private:
  Repeat(Odometry odometry, std::unique_ptr<map::PoseGraph> map, Localizer localizer);

  Odometry odometry_;
  std::unique_ptr<map::PoseGraph> map_;  // at a fixed address: the localizer points into it
  Localizer localizer_;
  bool localized_once_ = false;
  int64_t last_localized_us_ = 0;
  map::VertexId m_prime_ = 0;              // map vertex of the last localized scan r'
  map::UncertainTransform T_rprime_mprime_;
  OdometrySince since_rprime_;             // T_r,r': the live scan relative to r'
  size_t num_localized_ = 0;
  double localization_s_ = 0.0;
};

}  // namespace whiteout::pipeline
