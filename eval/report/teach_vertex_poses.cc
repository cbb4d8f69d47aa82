#include "eval/report/teach_vertex_poses.h"

namespace whiteout::eval::report {

Result<std::vector<PlacedVertex>> TeachVertexPoses(const map::PoseGraph& graph) {
  const std::vector<map::VertexId> ids = graph.RunVertices(map::kTeachRun);
  if (ids.empty()) return Error{"the map has no teach vertices"};
  std::vector<PlacedVertex> out;
  out.push_back({ids.front(), geometry::SE3()});
  for (size_t k = 1; k < ids.size(); ++k) {
    // T_{k,k-1} maps frame k-1 into frame k; the pose of k in v0 is T_v0,k-1 inv(T_{k,k-1}).
    auto edge = graph.RelativeTransform(ids[k - 1], ids[k]);
    if (!edge.ok())
      return Error{"teach vertices " + std::to_string(ids[k - 1]) + " and " +
                   std::to_string(ids[k]) + ": " + edge.error().message};
    out.push_back({ids[k], out.back().T_v0_v * edge->T.Inverse()});
  }
  return out;
}

}  // namespace whiteout::eval::report
