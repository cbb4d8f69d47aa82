#include "sim/world/internal/cross_streets.h"

#include <algorithm>
#include <cmath>

#include "sim/world/random.h"

namespace whiteout::sim::internal {
namespace {

constexpr uint64_t kStreamCrossStreets = 0x43524f53;  // "CROS"
constexpr double kMinSpacingM = 180.0, kMaxSpacingM = 460.0;
// Straight for this far either side of the centre line (the allowance and a car length):
// tangents within kMaxBendRad of each other.
constexpr double kStraightM = 25.0;
constexpr double kMaxBendRad = 10.0 * M_PI / 180.0;

}  // namespace

std::vector<double> PlaceCrossStreets(const RouteFrame& route, uint64_t seed) {
  std::vector<double> out;
  Rng rng(HashSeed({seed, kStreamCrossStreets}));
  const double length = route.length_m();
  for (double s = rng.Uniform(0.0, kMaxSpacingM); s < length; s += rng.Uniform(kMinSpacingM, kMaxSpacingM)) {
    if (s < kStraightM || s > length - kStraightM) continue;
    const Eigen::Vector2d a = route.At(s - kStraightM).t, b = route.At(s + kStraightM).t;
    if (std::acos(std::clamp(a.dot(b), -1.0, 1.0)) > kMaxBendRad) continue;
    out.push_back(s);
  }
  return out;
}

bool NearCrossStreet(const std::vector<double>& cross_s_m, double s0, double s1, double margin_m) {
  for (double c : cross_s_m)
    if (s1 + margin_m > c - kCrossAllowanceHalfM && s0 - margin_m < c + kCrossAllowanceHalfM) return true;
  return false;
}

}  // namespace whiteout::sim::internal
