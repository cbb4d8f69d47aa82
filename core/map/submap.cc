#include "core/map/submap.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <unordered_map>

namespace whiteout::map {
namespace {

struct VoxelKey {
  int64_t x, y, z;
  bool operator==(const VoxelKey&) const = default;
};

struct VoxelKeyHash {
  size_t operator()(const VoxelKey& k) const {
    // The usual spatial-hash primes (Teschner et al. 2003).
    return static_cast<size_t>(static_cast<uint64_t>(k.x) * 73856093ULL ^
                               static_cast<uint64_t>(k.y) * 19349669ULL ^
                               static_cast<uint64_t>(k.z) * 83492791ULL);
  }
};

VoxelKey KeyOf(const Eigen::Vector3f& p, double voxel_m) {
  return {static_cast<int64_t>(std::floor(p.x() / voxel_m)),
          static_cast<int64_t>(std::floor(p.y() / voxel_m)),
          static_cast<int64_t>(std::floor(p.z() / voxel_m))};
}

double SquaredDistanceToCentre(const Eigen::Vector3f& p, const VoxelKey& k, double voxel_m) {
  const double cx = (static_cast<double>(k.x) + 0.5) * voxel_m;
  const double cy = (static_cast<double>(k.y) + 0.5) * voxel_m;
  const double cz = (static_cast<double>(k.z) + 0.5) * voxel_m;
  const double dx = p.x() - cx, dy = p.y() - cy, dz = p.z() - cz;
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

void AddScanToSubmap(const cloud::PointCloud& scan, const geometry::SE3& T_vertex_scan,
                     double voxel_size_m, cloud::PointCloud* submap) {
  const Eigen::Matrix3f C = T_vertex_scan.Rotation().Matrix().cast<float>();
  const Eigen::Vector3f t = T_vertex_scan.Translation().cast<float>();
  const double dt_offset_s = static_cast<double>(scan.stamp_us - submap->stamp_us) * 1e-6;
  const bool downsample = voxel_size_m > 0.0;

  std::unordered_map<VoxelKey, size_t, VoxelKeyHash> occupied;
  if (downsample) {
    occupied.reserve(submap->points.size() + scan.points.size());
    for (size_t i = 0; i < submap->points.size(); ++i) {
      const VoxelKey key = KeyOf(submap->points[i].position, voxel_size_m);
      auto [it, inserted] = occupied.try_emplace(key, i);
      // A submap built elsewhere may hold two points in one voxel; remember the nearest.
      if (!inserted && SquaredDistanceToCentre(submap->points[i].position, key, voxel_size_m) <
                           SquaredDistanceToCentre(submap->points[it->second].position, key,
                                                   voxel_size_m)) {
        it->second = i;
      }
    }
  }
  submap->points.reserve(submap->points.size() + scan.points.size());
  for (const cloud::CloudPoint& p : scan.points) {
    cloud::CloudPoint q = p;
    q.position = C * p.position + t;
    q.normal = C * p.normal;
    q.dt_s = static_cast<double>(static_cast<float>(p.dt_s + dt_offset_s));
    if (!q.position.allFinite()) continue;  // no voxel for it, and no use to ICP
    if (!downsample) {
      submap->points.push_back(q);
      continue;
    }
    const VoxelKey key = KeyOf(q.position, voxel_size_m);
    auto [it, inserted] = occupied.try_emplace(key, submap->points.size());
    if (inserted) {
      submap->points.push_back(q);
    } else if (SquaredDistanceToCentre(q.position, key, voxel_size_m) <
               SquaredDistanceToCentre(submap->points[it->second].position, key, voxel_size_m)) {
      submap->points[it->second] = q;
    }
  }
}

void SubmapAccumulator::AddScan(cloud::PointCloud scan, const geometry::SE3& T_odom_scan) {
  scans_.push_back({std::move(scan), T_odom_scan});
  while (static_cast<int>(scans_.size()) > std::max(config_.num_scans, 1)) scans_.pop_front();
}

cloud::PointCloud SubmapAccumulator::Build(const geometry::SE3& T_odom_vertex,
                                           int64_t vertex_stamp_us) const {
  cloud::PointCloud submap;
  submap.stamp_us = vertex_stamp_us;
  const geometry::SE3 T_vertex_odom = T_odom_vertex.Inverse();
  // Newest first: on a tie the newest scan's point stays.
  for (auto it = scans_.rbegin(); it != scans_.rend(); ++it) {
    AddScanToSubmap(it->scan, T_vertex_odom * it->T_odom_scan, config_.voxel_size_m, &submap);
  }
  return submap;
}

}  // namespace whiteout::map
