#include "tests/support/simulated_window.h"

#include <doctest/doctest.h>

#include <utility>

#include "sim/route/route.h"
#include "tests/support/shared_data.h"

namespace whiteout::testing {

std::unique_ptr<sim::SimulatedSequence> SimulatedWindow(double start_m, double length_m,
                                                        bool lidar, bool radar,
                                                        const std::string& drive) {
  sim::SimulationOptions options;  // the world along the window's own streets
  options.with_lidar = lidar;
  options.with_radar = radar;
  return SimulatedWindow(start_m, length_m, options, drive);
}

std::unique_ptr<sim::SimulatedSequence> SimulatedWindow(double start_m, double length_m,
                                                        const sim::SimulationOptions& options,
                                                        const std::string& drive) {
  auto route = sim::LoadBoreasRoute(SharedDataPath(drive), SharedDataPath("boreas-calib"),
                                    start_m, length_m);
  REQUIRE_MESSAGE(route.ok(), route.error().message);
  auto seq = sim::SimulatedSequence::Create(std::move(*route), options);
  REQUIRE_MESSAGE(seq.ok(), seq.error().message);
  return std::move(*seq);
}

}  // namespace whiteout::testing
