// The teach run's vertices placed in the frame of its first vertex by compounding the
// temporal (odometry) edges: what "the map from above" and a merged map cloud need.
#pragma once

#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "core/map/pose_graph.h"

namespace whiteout::eval::report {

struct PlacedVertex {
  map::VertexId id = 0;
  geometry::SE3 T_v0_v;  // maps points of this vertex's frame into the first vertex's frame
};

// An error when the teach run is empty or its chain is broken.
Result<std::vector<PlacedVertex>> TeachVertexPoses(const map::PoseGraph& graph);

}  // namespace whiteout::eval::report
