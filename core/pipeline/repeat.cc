#include "core/pipeline/repeat.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

namespace whiteout::pipeline {

using geometry::Matrix6d;

namespace {
// At most this many re-searches along the map's chain for the closest vertex (each reaches
// LocalizationPriorConfig::search_window vertices further: 20 x 5 x 10 m = 1 km).
constexpr int kMaxPriorHops = 20;
}  // namespace

Repeat::Repeat(Odometry odometry, std::unique_ptr<map::PoseGraph> map, Localizer localizer)
    : odometry_(std::move(odometry)), map_(std::move(map)), localizer_(std::move(localizer)) {
  const LocalizationConfig& lc = localizer_.config();
  m_prime_ = map_->RunVertices(map::kTeachRun).front();
  Matrix6d initial = Matrix6d::Zero();
  initial.diagonal().head<3>().setConstant(lc.initial_sigma_m * lc.initial_sigma_m);
  initial.diagonal().tail<3>().setConstant(lc.initial_sigma_rad * lc.initial_sigma_rad);
  T_rprime_mprime_ = {geometry::SE3(), initial};
}

Result<Repeat> Repeat::Create(const OdometryConfig& odometry, const LocalizationConfig& config,
                              map::PoseGraph map, const map::MapSensor& live) {
  if (map.RunVertices(map::kTeachRun).empty())
    return Error{"repeat: the map has no teach vertices"};
  auto odom = Odometry::Create(odometry, live.T_robot_sensor);
  if (!odom.ok()) return odom.error();
  auto owned = std::make_unique<map::PoseGraph>(std::move(map));
  auto localizer = Localizer::Create(config, *owned, live);
  if (!localizer.ok()) return localizer.error();
  return Repeat(std::move(*odom), std::move(owned), std::move(*localizer));
}

bool Repeat::searching(int64_t stamp_us) const {
  return !localized_once_ ||
         1e-6 * static_cast<double>(stamp_us - last_localized_us_) > localizer_.config().lost_after_s;
}

Result<RepeatFrame> Repeat::Push(cloud::PointCloud features) {
  auto out = odometry_.Push(std::move(features));
  if (!out.ok()) return Error{"repeat: " + out.error().message};
  RepeatFrame frame;
  frame.odometry = out->estimate;
  const OdometryEstimate& f = frame.odometry;
  if (odometry_.num_scans() == 1)
    since_rprime_.Reset(f);
  else
    since_rprime_.Add(f);
  // The first scan is not motion compensated (its motion is unknown until the second): the
  // first localization waits for a compensated one.
  if (!localized_once_ && !f.registered) {
    frame.localization.status = LocalizationStatus::kWaitingForMotion;
    frame.localization.reason = odometry_.num_scans() == 1
                                    ? "the first scan's motion is not known yet"
                                    : "odometry did not register this scan";
    return frame;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto prior = map::FindClosestMapVertex(
      *map_, m_prime_, map::Compose(since_rprime_.T_ra(), T_rprime_mprime_),
      localizer_.config().prior);
  if (!prior.ok()) return Error{"repeat: localization prior: " + prior.error().message};
  // The search looks a few vertices either side of m'; after a long stretch without a
  // localization the robot can be beyond them, so follow the chain while the closest vertex
  // keeps moving (each hop composes the map's own edges onto the prior).
  for (int hop = 0; hop < kMaxPriorHops; ++hop) {
    auto further = map::FindClosestMapVertex(*map_, prior->m, prior->T_rm_check,
                                             localizer_.config().prior);
    if (!further.ok() || further->m == prior->m) break;
    prior = std::move(further);
  }
  const LocalizationConfig& lc = localizer_.config();
  const bool search = searching(f.stamp_us);
  if (prior->distance_m > lc.max_vertex_distance_m) {
    frame.localization.status = LocalizationStatus::kNoVertexNear;
    frame.localization.vertex = prior->m;
    frame.localization.T_rm = prior->T_rm_check;
    frame.localization.reason = fmt::format(
        "the prior puts the robot {:.1f} m from the closest vertex ({}); the limit is {:.1f} m",
        prior->distance_m, prior->m, lc.max_vertex_distance_m);
    localization_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return frame;
  }
  // Searching again after a loss: starts along the heading over +-3 sigma of the prior there.
  int offsets = lc.initial_offsets;
  if (search && localized_once_) {
    const double sigma_along_m = std::sqrt(std::max(0.0, prior->T_rm_check.covariance(0, 0)));
    offsets = std::clamp(static_cast<int>(std::ceil(3.0 * sigma_along_m / lc.initial_offset_step_m)),
                         lc.initial_offsets, std::max(lc.initial_offsets, lc.max_search_offsets));
  }
  frame.localization = localizer_.Localize(out->scan_r, prior->m, prior->T_rm_check, search, offsets);
  localization_s_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!frame.localization.localized()) return frame;
  localized_once_ = true;
  last_localized_us_ = f.stamp_us;
  m_prime_ = prior->m;
  T_rprime_mprime_ = frame.localization.T_rm;
  since_rprime_.Reset(f);
  ++num_localized_;
  return frame;
}

}  // namespace whiteout::pipeline
