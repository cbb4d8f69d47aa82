// A simulated window of one of the real drives in ../shared/data: the drive's own trajectory
// and stamps from `start_m` for `length_m` metres of path, rendered in the world built along
// that window (end-to-end tests; a failure to load or build fails the calling test).
#pragma once

#include <memory>
#include <string>

#include "sim/sequence/simulated_sequence.h"

namespace whiteout::testing {

inline constexpr const char* kTeachDrive = "boreas-gt/boreas-2021-08-05-13-34";

std::unique_ptr<sim::SimulatedSequence> SimulatedWindow(double start_m, double length_m,
                                                        bool lidar = true, bool radar = true,
                                                        const std::string& drive = kTeachDrive);
// The same with the given simulation options (traffic, weather, ...).
std::unique_ptr<sim::SimulatedSequence> SimulatedWindow(double start_m, double length_m,
                                                        const sim::SimulationOptions& options,
                                                        const std::string& drive = kTeachDrive);

}  // namespace whiteout::testing
