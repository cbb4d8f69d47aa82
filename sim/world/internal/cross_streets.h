// Where local cross streets meet the road the World is built along: at right angles, one
// every 180-460 m (the spacing of the traffic lights the two real Boreas drives of the route
// stop at: 184, 191, 274, 392 and 462 m apart between 812 and 1739 m of path), only where
// the road runs straight for the cross street's width either way (a turn of the route is
// itself a junction, which the single road ribbon cannot branch at).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/world/internal/route_frame.h"

namespace whiteout::sim::internal {

// A Toronto local road: a 20 m (66 ft) road allowance with an 8.5 m pavement (City of
// Toronto road classification, local road), two 4.25 m lanes.
inline constexpr double kCrossAllowanceHalfM = 10.05;
inline constexpr double kCrossPavementHalfM = 4.25;

// Arc lengths of the cross streets' centre lines along `route`, ascending; the same for the
// same route and seed.
std::vector<double> PlaceCrossStreets(const RouteFrame& route, uint64_t seed);

// True if [s0, s1] comes within margin_m of a cross street's road allowance.
bool NearCrossStreet(const std::vector<double>& cross_s_m, double s0, double s1, double margin_m);

}  // namespace whiteout::sim::internal
