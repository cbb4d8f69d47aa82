// The traffic's prototypes as Embree scenes (private to //sim/world): a SweepScene
// instances them, one instance per agent, with its motion over the sweep.
#pragma once

#include <embree3/rtcore.h>

#include <vector>

#include "sim/world/traffic.h"

namespace whiteout::sim {

struct Traffic::Geometry {
  RTCDevice device = nullptr;
  std::vector<RTCScene> prototypes;                // one scene per AgentPrototype
  std::vector<std::vector<int>> geometry_material;  // per prototype: geomID -> material

  ~Geometry() {
    for (RTCScene s : prototypes) rtcReleaseScene(s);
    if (device) rtcReleaseDevice(device);
  }
};

// Builds the Embree scenes of the prototypes; an error if Embree fails.
Result<std::shared_ptr<const Traffic::Geometry>> BuildTrafficGeometry(
    const std::vector<AgentPrototype>& prototypes);

}  // namespace whiteout::sim
