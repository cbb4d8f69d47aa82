// The procedural layout along the route: road ribbon, terrain, and every object,
// emitted into a MeshBuilder with one WorldObject entry per object.
#pragma once

#include <vector>

#include "sim/world/internal/mesh_builder.h"
#include "sim/world/internal/route_frame.h"
#include "sim/world/world.h"

namespace whiteout::sim::internal {

// Road cross-section (lateral offsets from the route, positive left). The route runs in
// the right travel lane; both sides have a parking lane.
inline constexpr double kCurbRightM = 4.3;
inline constexpr double kCurbLeftM = 7.8;
inline constexpr double kCurbHeightM = 0.12;
inline constexpr double kSidewalkWidthM = 3.5;

// Emits the whole scene, with the cross streets at arc lengths cross_s_m (ascending; see
// cross_streets.h). objects[i].kind is set; extents are filled in by the caller.
Status BuildLayout(const RouteFrame& route, const WorldConfig& config, const std::vector<double>& cross_s_m,
                   MeshBuilder& mesh, std::vector<WorldObject>& objects);

}  // namespace whiteout::sim::internal
