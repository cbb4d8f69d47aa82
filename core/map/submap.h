// Vertex submaps (paper, Sec. III-A): the last n = 3 motion-compensated scans accumulated
// in the vertex frame, voxel-downsampled so a submap stays bounded however the scans
// overlap.
#pragma once

#include <cstdint>
#include <deque>

#include "core/cloud/point_cloud.h"
#include "core/geometry/se3.h"

namespace whiteout::map {

// Adds `scan` (points in the scan frame, already motion compensated) to `submap` (points in
// the vertex frame) through T_vertex_scan: positions and normals are transformed, dt_s is
// re-referenced to submap->stamp_us (and rounded to float32, its on-disk precision). With
// voxel_size_m > 0 at most one point is kept per cubic voxel: the one nearest the voxel
// centre, the existing point on a tie. With voxel_size_m <= 0 every point is kept.
// Points with a non-finite position are dropped.
void AddScanToSubmap(const cloud::PointCloud& scan, const geometry::SE3& T_vertex_scan,
                     double voxel_size_m, cloud::PointCloud* submap);

struct SubmapConfig {
  int num_scans = 3;          // the paper's n
  double voxel_size_m = 0.3;  // lidar; radar maps use 1.0 m as its running map
};

// Keeps the latest num_scans scans with their poses in the odometry frame and builds a
// vertex submap from them when the vertex policy fires.
class SubmapAccumulator {
 public:
  explicit SubmapAccumulator(const SubmapConfig& config = {}) : config_(config) {}

  // `scan` is motion compensated into its own frame at scan.stamp_us; T_odom_scan its pose.
  void AddScan(cloud::PointCloud scan, const geometry::SE3& T_odom_scan);
  // The retained scans in the frame of a vertex at T_odom_vertex, stamped vertex_stamp_us.
  cloud::PointCloud Build(const geometry::SE3& T_odom_vertex, int64_t vertex_stamp_us) const;

  size_t num_scans() const { return scans_.size(); }
  void Clear() { scans_.clear(); }
  const SubmapConfig& config() const { return config_; }

 private:
  struct PosedScan {
    cloud::PointCloud scan;
    geometry::SE3 T_odom_scan;
  };
  SubmapConfig config_;
  std::deque<PosedScan> scans_;
};

}  // namespace whiteout::map
