// A taught map as if its teach drive had left the route for a while: the teach-run vertices
// between `from_m` and `to_m` along the run (path length from its first vertex) are gone, and
// one temporal edge carries the relative pose across the gap, compounded from the edges it
// replaces (what a teach that went round by other streets would hold). A repeat along the
// whole route then drives that stretch with no vertex near: for end-to-end tests of a
// repeat that leaves the taught route and rejoins it.
#pragma once

#include "core/base/result.h"
#include "core/map/pose_graph.h"

namespace whiteout::testing {

struct DetourMap {
  map::PoseGraph graph;
  map::VertexId last_before = 0, first_after = 0;  // ids in `graph`, joined by the gap edge
  double gap_m = 0.0;  // path length of the teach run between the two
};

// Only maps of a single (teach) run; at least one vertex must remain on each side.
Result<DetourMap> MapWithDetour(const map::PoseGraph& taught, double from_m, double to_m);

}  // namespace whiteout::testing
