// The world's material table: lidar albedo at 905 nm and radar backscatter/transmission
// at 77 GHz for each surface class the procedural scene uses.
#pragma once

#include <string>
#include <vector>

#include "sim/world/world.h"

namespace whiteout::sim {

enum MaterialId : int {
  kMatAsphalt = 0,
  kMatLanePaint,
  kMatConcrete,
  kMatGrass,
  kMatSnowCover,
  kMatSnowbank,
  kMatBrick,
  kMatPlaster,
  kMatBark,
  kMatFoliage,
  kMatMetalPole,
  kMatSignFace,
  kMatChainLink,
  kMatWoodFence,
  kMatHedge,
  kMatCarDark,
  kMatCarMid,
  kMatCarLight,
  kMatContainer,
  kMatClothing,      // pedestrians and cyclists (sim/world/traffic)
  kMatBicycle,
  kMatSpokedWheel,
  kNumMaterials,
};

struct MaterialEntry {
  std::string name;
  Material material;
};

// Indexed by MaterialId.
const std::vector<MaterialEntry>& MaterialTable();

}  // namespace whiteout::sim
