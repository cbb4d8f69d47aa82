#include "sim/radar/world_radar_scene.h"

#include <algorithm>
#include <array>

#include "sim/world/materials.h"

namespace whiteout::sim {

namespace {

// Relative permittivity (real part) of building materials at 1-100 GHz, ITU-R P.2040-1
// Table 3: concrete 5.24, brick 3.91, plasterboard 2.73 (the world's plaster facades).
float Permittivity(int material_id) {
  switch (material_id) {
    case kMatConcrete: return 5.24f;
    case kMatBrick: return 3.91f;
    case kMatPlaster: return 2.73f;
    default: return 0.0f;
  }
}

}  // namespace

int WorldRadarScene::Convert(std::span<const SurfaceHit> hits, std::span<RadarHit> out) const {
  const int n = int(std::min(hits.size(), out.size()));
  for (int i = 0; i < n; ++i) {
    const Material& m = world_.material(hits[i].material_id);
    out[i] = RadarHit{float(hits[i].range_m), float(hits[i].cos_incidence), m.radar_reflectivity,
                      m.radar_transmission};
    if (hits[i].geometry_id == kMovingObject) {
      out[i].velocity = hits[i].velocity_local;
      continue;
    }
    // Only facades: the road's concrete strips are seen at grazing angles the ray model
    // already covers with its ground bounce.
    if (world_.objects()[hits[i].geometry_id].kind == ObjectKind::kBuilding) {
      out[i].permittivity = Permittivity(hits[i].material_id);
      out[i].normal = hits[i].normal_local;
    }
  }
  return n;
}

int WorldRadarScene::Trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit,
                           float far_m, std::span<RadarHit> out) const {
  std::array<SurfaceHit, 16> hits;
  const size_t want = std::min(out.size(), hits.size());
  const int n = world_.AllHits(origin, dir_unit, far_m, std::span<SurfaceHit>(hits.data(), want));
  return Convert(std::span<const SurfaceHit>(hits.data(), size_t(n)), out);
}

int WorldRadarScene::TraceAt(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir_unit,
                             float far_m, int64_t t_us, std::span<RadarHit> out) const {
  if (!sweep_) return Trace(origin, dir_unit, far_m, out);
  std::array<SurfaceHit, 16> hits;
  const size_t want = std::min(out.size(), hits.size());
  const int n = sweep_->AllHits(origin, dir_unit, far_m, double(t_us + time_offset_us_) * 1e-6,
                                std::span<SurfaceHit>(hits.data(), want));
  return Convert(std::span<const SurfaceHit>(hits.data(), size_t(n)), out);
}

}  // namespace whiteout::sim
