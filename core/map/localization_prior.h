// The repeat pass's localization prior (paper, Sec. III-A, eq. 1):
//   T_rm_check = T_rk * T_kk' * T_k'm' * T_m'm
// r: live robot frame; k: latest vertex of the repeat run; k': latest repeat vertex
// localized to the map; m': its map vertex; m: the map vertex spatially closest to r,
// found by walking the map run's chain near m'. Covariances are compounded along the way
// (uncertain_transform.h: left perturbations, independent factors, first order).
#pragma once

#include "core/base/result.h"
#include "core/map/pose_graph.h"
#include "core/map/uncertain_transform.h"

namespace whiteout::map {

struct LocalizationPriorConfig {
  // Map vertices examined on each side of m' along its run's temporal chain.
  int search_window = 5;
};

struct LocalizationPrior {
  VertexId m = 0;                  // the closest map vertex
  UncertainTransform T_rm_check;   // prior on the live frame relative to m
  double distance_m = 0.0;         // |position of r in frame m| under the prior
};

// Picks m among m' and up to search_window vertices before and after it in m''s run,
// minimising the distance from m's origin to the live robot: |translation of T_mr| with
// T_mr = (T_rm' T_m'm)^-1. Returns T_rm_check = T_rm' T_m'm with its covariance. The
// first (nearest along the chain, m' first) wins a tie.
Result<LocalizationPrior> FindClosestMapVertex(const PoseGraph& graph, VertexId m_prime,
                                               const UncertainTransform& T_r_mprime,
                                               const LocalizationPriorConfig& config = {});

// Eq. 1 from the graph: T_kk' along the repeat run's temporal edges k' -> k, T_k'm' from
// the edge joining k' and m', then FindClosestMapVertex. T_rk is the odometry estimate of
// the live frame relative to k. k == k' is allowed (T_kk' = identity).
Result<LocalizationPrior> ComputeLocalizationPrior(const PoseGraph& graph, VertexId k,
                                                   const UncertainTransform& T_rk,
                                                   VertexId k_prime, VertexId m_prime,
                                                   const LocalizationPriorConfig& config = {});

// The edge a successful localization adds (paper, eq. 2): T_km = T_rk^-1 T_rm, from map
// vertex m to repeat vertex k, with the covariances of the odometry T_rk and of the
// localization T_rm compounded as independent. Add it with PoseGraph::SetEdge so a newer
// result for the same pair replaces the older one.
Edge MakeLocalizationEdge(VertexId k, VertexId m, const UncertainTransform& T_rk,
                          const UncertainTransform& T_rm);

}  // namespace whiteout::map
