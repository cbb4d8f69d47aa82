// Velodyne Alpha-Prime (VLS-128) geometry: 128 lasers over -25..+15 deg, 0.1 deg apart
// around the horizon and spreading out towards both ends of the fan.
#pragma once

#include <array>

namespace whiteout::sim {

inline constexpr int kAlphaPrimeLasers = 128;

// Elevation of each laser in degrees, ascending; laser_id i has elevation [i].
const std::array<double, kAlphaPrimeLasers>& AlphaPrimeElevationsDeg();

}  // namespace whiteout::sim
