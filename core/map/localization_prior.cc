#include "core/map/localization_prior.h"

#include <optional>
#include <string>

namespace whiteout::map {

Result<LocalizationPrior> FindClosestMapVertex(const PoseGraph& graph, VertexId m_prime,
                                               const UncertainTransform& T_r_mprime,
                                               const LocalizationPriorConfig& config) {
  if (!graph.HasVertex(m_prime)) {
    return Error{"localization prior: unknown map vertex " + std::to_string(m_prime)};
  }
  if (Status s = CheckTransform(T_r_mprime.T); !s) {
    return Error{"localization prior: T_rm': " + s.error().message};
  }
  LocalizationPrior best;
  best.m = m_prime;
  best.T_rm_check = T_r_mprime;
  best.distance_m = T_r_mprime.T.Inverse().Translation().norm();

  // Walk each way from m', carrying T_m'n, so each step costs one composition.
  for (const bool forward : {true, false}) {
    VertexId current = m_prime;
    UncertainTransform T_mprime_current;  // identity
    for (int step = 0; step < config.search_window; ++step) {
      const std::optional<VertexId> next =
          forward ? graph.NextInRun(current) : graph.PreviousInRun(current);
      if (!next) break;
      Result<UncertainTransform> T_current_next = graph.RelativeTransform(*next, current);
      if (!T_current_next) return Error{"localization prior: " + T_current_next.error().message};
      T_mprime_current = Compose(T_mprime_current, *T_current_next);
      current = *next;
      const UncertainTransform T_rm = Compose(T_r_mprime, T_mprime_current);
      const double distance_m = T_rm.T.Inverse().Translation().norm();
      if (distance_m < best.distance_m) best = {current, T_rm, distance_m};
    }
  }
  return best;
}

Result<LocalizationPrior> ComputeLocalizationPrior(const PoseGraph& graph, VertexId k,
                                                   const UncertainTransform& T_rk,
                                                   VertexId k_prime, VertexId m_prime,
                                                   const LocalizationPriorConfig& config) {
  for (VertexId id : {k, k_prime, m_prime}) {
    if (!graph.HasVertex(id)) {
      return Error{"localization prior: unknown vertex " + std::to_string(id)};
    }
  }
  Result<std::vector<VertexId>> path = graph.FindPath(k_prime, k, /*temporal_only=*/true);
  if (!path) return Error{"localization prior: T_kk': " + path.error().message};
  Result<UncertainTransform> T_k_kprime = graph.ComposePath(*path);
  if (!T_k_kprime) return Error{"localization prior: T_kk': " + T_k_kprime.error().message};
  Result<UncertainTransform> T_kprime_mprime = graph.RelativeTransform(m_prime, k_prime);
  if (!T_kprime_mprime) {
    return Error{"localization prior: T_k'm': " + T_kprime_mprime.error().message};
  }
  const UncertainTransform T_r_mprime = Compose(Compose(T_rk, *T_k_kprime), *T_kprime_mprime);
  return FindClosestMapVertex(graph, m_prime, T_r_mprime, config);
}

Edge MakeLocalizationEdge(VertexId k, VertexId m, const UncertainTransform& T_rk,
                          const UncertainTransform& T_rm) {
  const UncertainTransform T_km = Compose(Invert(T_rk), T_rm);
  Edge e;
  e.from = m;
  e.to = k;
  e.kind = EdgeKind::kSpatial;
  e.T_to_from = T_km.T;
  e.covariance = T_km.covariance;
  return e;
}

}  // namespace whiteout::map
