// Radar-to-lidar localization (paper, Sec. III-C): a spinning radar sees a plane, so the
// lidar submap it is localized against is cut along that plane first.
#pragma once

#include "core/cloud/point_cloud.h"
#include "core/geometry/se3.h"

namespace whiteout::pipeline {

// The lidar submap (vertex frame) reduced to points within max_elevation_rad of the radar
// plane whose normals are within max_normal_z of horizontal, moved into the plane with
// normals renormalized in it; T_vertex_radar is the live radar's pose in the vertex frame
// (under the localization prior).
cloud::PointCloud FlattenToRadarPlane(const cloud::PointCloud& lidar_submap,
                                      const geometry::SE3& T_vertex_radar,
                                      double max_elevation_rad, double max_normal_z);

}  // namespace whiteout::pipeline
