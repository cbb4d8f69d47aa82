#include "sim/lidar/alpha_prime.h"

#include <doctest/doctest.h>

#include <cmath>

namespace whiteout::sim {
namespace {

TEST_CASE("Alpha-Prime elevation table: 128 lasers over -25..+15 deg, 0.1 deg at the horizon") {
  const auto& e = AlphaPrimeElevationsDeg();
  CHECK(e.front() == doctest::Approx(-25.0).epsilon(1e-6));
  CHECK(e.back() == doctest::Approx(15.0).epsilon(1e-6));
  int near_horizon = 0;
  double max_step = 0;
  for (size_t i = 1; i < e.size(); ++i) {
    const double step = e[i] - e[i - 1];
    CHECK(step > 0.099);
    max_step = std::max(max_step, step);
    if (e[i] > -3.0 && e[i] < 1.0) CHECK(step == doctest::Approx(0.1).epsilon(1e-6));
    if (e[i] >= -3.0 && e[i] <= 1.0) ++near_horizon;
  }
  CHECK(near_horizon >= 40);  // a third of the lasers within 4 deg of the horizon
  CHECK(max_step < 1.5);
  // Spacing grows away from the dense band on both sides.
  CHECK(e[1] - e[0] > e[11] - e[10]);
  CHECK(e[127] - e[126] > e[117] - e[116]);
}

}  // namespace
}  // namespace whiteout::sim
