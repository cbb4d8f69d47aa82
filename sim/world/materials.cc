#include "sim/world/materials.h"

namespace whiteout::sim {

// Lidar albedos: asphalt ~0.1, concrete ~0.3, vegetation is bright in the near infrared,
// retro-reflective sign sheeting and lane paint much brighter than any diffuse surface.
// Radar: metal and building corners scatter strongly; foliage and chain-link mostly pass.
const std::vector<MaterialEntry>& MaterialTable() {
  //                                      lidar  radar  radar_tx lidar_tx
  static const std::vector<MaterialEntry> table = {
      {"asphalt", {0.10f, 0.05f, 0.0f, 0.0f}},
      {"lane_paint", {0.60f, 0.05f, 0.0f, 0.0f}},
      {"concrete", {0.30f, 0.30f, 0.0f, 0.0f}},
      {"grass", {0.40f, 0.15f, 0.0f, 0.0f}},
      {"snow_cover", {0.85f, 0.15f, 0.0f, 0.0f}},
      {"snowbank", {0.80f, 0.25f, 0.3f, 0.0f}},
      {"brick", {0.30f, 0.80f, 0.0f, 0.0f}},
      {"plaster", {0.55f, 0.70f, 0.0f, 0.0f}},
      {"bark", {0.25f, 0.50f, 0.1f, 0.0f}},
      {"foliage", {0.45f, 0.15f, 0.85f, 0.55f}},
      {"metal_pole", {0.35f, 1.00f, 0.0f, 0.0f}},
      {"sign_face", {0.95f, 1.00f, 0.0f, 0.0f}},
      {"chain_link", {0.25f, 0.60f, 0.5f, 0.65f}},
      {"wood_fence", {0.35f, 0.40f, 0.2f, 0.0f}},
      {"hedge", {0.40f, 0.30f, 0.5f, 0.15f}},
      {"car_dark", {0.06f, 1.00f, 0.0f, 0.0f}},
      {"car_mid", {0.25f, 1.00f, 0.0f, 0.0f}},
      {"car_light", {0.60f, 1.00f, 0.0f, 0.0f}},
      {"container", {0.40f, 1.00f, 0.0f, 0.0f}},
      // Traffic. Radar: at 77 GHz a pedestrian's RCS is about -8 dBsm (Yamada et al. 2005,
      // "Radar cross section for pedestrian in 76 GHz band"), a car's 10-20 dBsm (Kamel et
      // al. 2017, W-band RCS measurements), a cyclist's -5..+5 dBsm (Belgiovane and Chen
      // 2017, "Bicycles and human riders backscattering at 77 GHz"). With a car's metal at
      // 1.0 over its ~2.5 m^2 front, a pedestrian's 0.85 m^2 at 0.05 is -18 dB below it,
      // the bicycle's frame and wheels about -10 dB. Lidar: clothing 0.1-0.5 at 905 nm
      // (dark to light fabric), 0.3; a spoked wheel lets ~80 % of beams through.
      {"clothing", {0.30f, 0.05f, 0.0f, 0.0f}},
      {"bicycle", {0.30f, 0.40f, 0.0f, 0.0f}},
      {"spoked_wheel", {0.30f, 0.40f, 0.6f, 0.8f}},
  };
  return table;
}

}  // namespace whiteout::sim
