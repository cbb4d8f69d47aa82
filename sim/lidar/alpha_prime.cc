#include "sim/lidar/alpha_prime.h"

#include <cmath>

namespace whiteout::sim {
namespace {

// Lasers are 0.1 deg apart in the core [-3, +1] deg (40 lasers); outside it the spacing
// grows linearly with the distance u from the core, s(u) = 0.1 + g u, so that 52 lasers
// reach -25 deg and 36 reach +15 deg. The number of lasers within u of the core edge is
// ln(1 + g u / 0.1) / g; g is solved for each side.
constexpr double kCoreLowDeg = -3.0, kStepDeg = 0.1;

double SolveGain(double extent_deg, int count) {
  double lo = 1e-6, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double g = 0.5 * (lo + hi);
    const double n = std::log(1.0 + g * extent_deg / kStepDeg) / g;
    (n > count ? lo : hi) = g;
  }
  return 0.5 * (lo + hi);
}

// Offset from the core edge of the k-th laser outside it (k = 1..count).
double OffsetOf(double g, int k) { return kStepDeg * (std::exp(g * k) - 1.0) / g; }

}  // namespace

const std::array<double, kAlphaPrimeLasers>& AlphaPrimeElevationsDeg() {
  static const std::array<double, kAlphaPrimeLasers> table = [] {
    std::array<double, kAlphaPrimeLasers> t{};
    constexpr int kCore = 40, kDown = 52, kUp = 36;
    static_assert(kCore + kDown + kUp == kAlphaPrimeLasers);
    const double g_down = SolveGain(kCoreLowDeg - (-25.0), kDown);
    int i = 0;
    for (int k = kDown; k >= 1; --k) t[static_cast<size_t>(i++)] = kCoreLowDeg - OffsetOf(g_down, k);
    for (int k = 0; k < kCore; ++k) t[static_cast<size_t>(i++)] = kCoreLowDeg + kStepDeg * k;
    // The core's last laser is at kCoreLowDeg + 3.9 deg; the upper fan starts from there.
    const double top_core = kCoreLowDeg + kStepDeg * (kCore - 1);
    const double g_up = SolveGain(15.0 - top_core, kUp);
    for (int k = 1; k <= kUp; ++k) t[static_cast<size_t>(i++)] = top_core + OffsetOf(g_up, k);
    return t;
  }();
  return table;
}

}  // namespace whiteout::sim
