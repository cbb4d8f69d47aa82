// A world that moves: cars driving both directions in the travel lanes of the street the
// World is built along, pedestrians and cyclists on its sidewalks, and cars crossing it on
// the World's cross streets. Each agent follows a closed-form motion (deterministic from the
// seed), so its pose and velocity are known at any time; SweepScene ray casts them at each
// ray's own time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "sim/world/world.h"

namespace whiteout::sim {

enum class AgentKind : uint8_t { kCar, kPedestrian, kCyclist };

struct TrafficConfig {
  // Flow per travel lane and direction. Toronto's road classification puts a minor
  // arterial at 8,000-20,000 vehicles a day; at 14,000 and the 7 % of daily traffic an
  // off-peak daytime hour carries (HCM 2010 hourly distribution), ~500 vehicles an hour a
  // direction.
  double flow_veh_per_h = 500.0;
  // Time headways are shifted exponential (HCM / Cowan M3) above this minimum: 1.5 s is
  // about the 1,900 veh/h/lane saturation flow of the HCM (1.9 s) less a margin.
  double min_headway_s = 1.5;
  // Ontario's default speed limit in built-up areas (Highway Traffic Act s.128): 50 km/h;
  // a lane's stream drives at a speed drawn uniformly +-10 % around it.
  double speed_limit_mps = 50.0 / 3.6;
  // Standstill spacing of queued cars, front to front: a 4.5 m car and ~2.5 m gap
  // (Newell's car-following jam spacing, 1/d = 140-150 veh/km/lane).
  double jam_spacing_m = 7.0;
  // Pedestrians an hour along each sidewalk, both directions (a suburban arterial's
  // mid-block volumes are tens to a hundred an hour); walking speed 1.34 +- 0.2 m/s
  // (Knoblauch et al. 1996, TRR 1538: mean walking speed of pedestrians under 65).
  double pedestrians_per_h = 60.0;
  // Cyclists an hour on each sidewalk, 4.5 +- 1 m/s (16 km/h: El-Geneidy et al. 2007,
  // Montreal cyclists' mean speed ~15-17 km/h).
  double cyclists_per_h = 8.0;
  // Cross streets (World::cross_street_s_m()), per approach: a Toronto local road carries
  // under 2,500 vehicles a day (City of Toronto road classification); 7 % of that in an
  // off-peak hour (as above), half each way: ~90 vehicles an hour an approach.
  double cross_flow_veh_per_h = 90.0;
  // Toronto's local-road speed limit, 40 km/h.
  double cross_speed_mps = 40.0 / 3.6;
  // The cross streets are stop-controlled minor roads (two-way stop): a car stops at its
  // stop line, then crosses when the road leaves it the critical headway, cars behind it
  // following at the follow-up headway (HCM 2010 Exhibit 19-10, minor-street through
  // movement across a two-lane major street: 6.5 s and 4.0 s).
  double critical_headway_s = 6.5;
  double follow_up_headway_s = 4.0;
  // Pulling away and braking to a stop: the medians of the real drives' 0-8 m/s starts and
  // 8-0 m/s stops (Boreas 2021-08-05 and 2021-09-02 ground truth: 1.7 and 1.5 m/s^2).
  double start_accel_mps2 = 1.7;
  double stop_decel_mps2 = 1.5;
};

// The ego vehicle's own drive (its sensor positions in the World's local frame over time):
// the cars in its lane queue behind and ahead of it along it.
struct EgoSample {
  double t_s;
  Eigen::Vector3d position_local;
};

struct Agent {
  AgentKind kind;
  int prototype;      // index into Traffic::prototypes()
  int direction;      // +1 along the road's arc length, -1 against it
  double lateral_m;   // offset from the road's centerline (positive left)
  // Motion along the road: free agents s(t) = s0 + direction * speed * (t - t0);
  // agents in the ego's lane follow it (Newell 2002): s(t) = s_ego(t + time_shift_s) +
  // space_shift_m (a leader ahead for positive shifts, a follower behind for negative).
  bool follows_ego = false;
  double s0_m = 0, speed_mps = 0;
  double time_shift_s = 0, space_shift_m = 0;
  // A car on cross street `cross_street` (an index into World::cross_street_s_m(); -1: on
  // the road). It drives across the road (direction +1: from its right side, u < 0, to its
  // left), lateral_m along the road's tangent (keeping right), at speed_mps: it enters at
  // the far end of its approach at enter_t_s, brakes to stand at distance stop_u_m from the
  // road (its stop line, or its place in the queue) from arrive_t_s to depart_t_s, then
  // pulls away across and out to the far end.
  int cross_street = -1;
  double enter_t_s = 0, arrive_t_s = 0, depart_t_s = 0, stop_u_m = 0;
};

struct AgentState {
  Eigen::Matrix3d R_local_agent = Eigen::Matrix3d::Identity();  // x forward, z up
  Eigen::Vector3d position_local = Eigen::Vector3d::Zero();     // on the ground, centre
  Eigen::Vector3d velocity_local = Eigen::Vector3d::Zero();
  double s_m = 0;                                               // arc length on the road
};

// The shape of one kind of agent: boxes in the agent's frame (x forward, y left, z up from
// the ground), each with its material.
struct AgentPrototype {
  AgentKind kind;
  Eigen::Vector3d size_m;  // length, width, height (bounding box)
  struct Part {
    Eigen::Vector3d base_center;  // centre of the bottom face
    Eigen::Vector3d size_m;       // along x, y, z
    int material_id;
  };
  std::vector<Part> parts;
};

class Traffic {
 public:
  // Agents over [t_begin_s, t_end_s] on the road of `world`, their draws from `seed`.
  // `ego` (ascending time, >= 2 samples) is the drive the lane's cars queue around.
  static Result<std::unique_ptr<Traffic>> Generate(const World& world, const TrafficConfig& config,
                                                   std::span<const EgoSample> ego,
                                                   double t_begin_s, double t_end_s,
                                                   uint64_t seed);

  const std::vector<Agent>& agents() const { return agents_; }
  const std::vector<AgentPrototype>& prototypes() const;
  // Arc length of the agent on the road at t (outside [0, road length]: not on the road).
  double ArcLengthAt(const Agent& agent, double t_s) const;
  bool OnRoad(const Agent& agent, double t_s) const;
  AgentState StateAt(const Agent& agent, double t_s) const;
  // The ego's arc length along the road at t (extrapolated at its end speeds).
  double EgoArcLength(double t_s) const;
  // The first time the ego reaches arc length s (-inf before its start, +inf if never).
  double EgoTimeAt(double s_m) const;
  double road_length_m() const { return road_length_m_; }
  const World& world() const { return world_; }

  struct Geometry;  // the prototypes as Embree scenes (sim/world/traffic_geometry.h)
  const Geometry& geometry() const { return *geometry_; }

 private:
  explicit Traffic(const World& world) : world_(world) {}
  const World& world_;
  std::vector<Agent> agents_;
  std::vector<double> ego_t_s_, ego_s_m_;  // monotone
  double road_length_m_ = 0;
  double t_begin_s_ = 0;
  double cross_length_m_ = 0;  // each approach, from the road's centre line out
  TrafficConfig config_;
  // A cross car's distance along its path (0 at its approach's far end) and speed at t.
  std::pair<double, double> CrossMotion(const Agent& agent, double t_s) const;
  void GenerateCrossTraffic(uint64_t seed, double t_begin_s, double t_end_s);
  std::shared_ptr<const Geometry> geometry_;
};

}  // namespace whiteout::sim
