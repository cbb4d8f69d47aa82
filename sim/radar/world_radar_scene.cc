#include "sim/radar/world_radar_scene.h"

#include <algorithm>
#include <array>

namespace whiteout::sim {

int WorldRadarScene::Trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit,
                           float far_m, std::span<RadarHit> out) const {
  std::array<SurfaceHit, 16> hits;
  const size_t want = std::min(out.size(), hits.size());
  const int n = world_.AllHits(origin, dir_unit, far_m, std::span<SurfaceHit>(hits.data(), want));
  for (int i = 0; i < n; ++i) {
    const Material& m = world_.material(hits[i].material_id);
    out[i] = RadarHit{float(hits[i].range_m), float(hits[i].cos_incidence), m.radar_reflectivity,
                      m.radar_transmission};
  }
  return n;
}

}  // namespace whiteout::sim
