// Pairs kept across the iterations of one ICP while they provably stay the map's nearest:
// each search also finds the second nearest map point (VoxelHashMap::NearestTwo, within the
// pairing distance plus a margin, at most the map's voxel), and while the query has moved
// less than half the gap between the two since, its nearest is still the same point (every
// other point is farther than second - moved, the old nearest nearer than first + moved);
// with nothing within that radius, nothing pairs while it moved less than the margin. The
// same pairs as a search every iteration, so the same estimates, with a fraction of the
// searches once the steps shrink (CtIcp and RunIcp on a VoxelHashMap, RegisterScans on a
// KdTree).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/cloud/voxel_hash_map.h"

namespace whiteout::estimation {

// One query point's last search.
struct KeptPair {
  Eigen::Vector3f at = Eigen::Vector3f::Zero();  // where the point was
  const cloud::MapPoint* first = nullptr;        // its nearest map point then, if any
  float first_m = 0.0f, second_m = -1.0f;        // their distances; second_m < 0: none yet
};

// The second nearest's search radius for a pairing distance: max_pair + margin, capped by
// the voxel (beyond it the 27-voxel search is not exact); -1 where pairs cannot be kept
// (margin 0, or a pairing distance beyond the voxel: those iterations always search).
inline float KeptPairRadius(double margin_m, double voxel_m, double max_pair_m) {
  if (margin_m <= 0.0 || max_pair_m > voxel_m) return -1.0f;
  return static_cast<float>(std::min(max_pair_m + margin_m, voxel_m));
}

// The map point p pairs with, as map.Nearest(p, max_pair).point would return it; `kept`
// is p's record, updated when a search is made (counted in *searches, if given). radius:
// where map.NearestTwo is exact, > max_pair (KeptPairRadius for a VoxelHashMap; a KdTree's
// is exact at any radius). Map: VoxelHashMap or KdTree, both summing a squared distance as
// dx^2 + dy^2 + dz^2 in that order.
template <typename Map>
const cloud::MapPoint* NearestKept(const Map& map, KeptPair* kept, const Eigen::Vector3f& p,
                                   float max_pair, float radius, size_t* searches = nullptr) {
  constexpr float kSlackM = 1e-5f;  // distances compared with this much to spare for rounding
  const float max_pair_sq = max_pair * max_pair;  // as Nearest accepts
  KeptPair& s = *kept;
  if (s.second_m >= 0.0f) {
    const float moved = (p - s.at).norm();
    if (s.first != nullptr) {
      if (s.first_m + moved < s.second_m - moved - kSlackM) {
        // Nearest's arithmetic for the distance, so the gate decides as it would.
        const Eigen::Vector3f& f = s.first->position;
        const float dx = f.x() - p.x(), dy = f.y() - p.y(), dz = f.z() - p.z();
        return dx * dx + dy * dy + dz * dz <= max_pair_sq ? s.first : nullptr;
      }
    } else if (moved < radius - max_pair - kSlackM) {
      return nullptr;  // nothing was within the radius
    }
  }
  if (searches != nullptr) ++*searches;
  const auto two = map.NearestTwo(p, radius);
  s = {p, two.first, std::sqrt(two.first_sq_m2), std::sqrt(two.second_sq_m2)};
  return two.first != nullptr && two.first_sq_m2 <= max_pair_sq ? two.first : nullptr;
}

}  // namespace whiteout::estimation
