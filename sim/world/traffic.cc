#include "sim/world/traffic.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/world/internal/layout.h"
#include "sim/world/materials.h"
#include "sim/world/random.h"
#include "sim/world/traffic_geometry.h"

namespace whiteout::sim {

namespace {

enum Stream : uint64_t { kStreamOncoming = 101, kStreamLane, kStreamWalkers, kStreamCyclists, kStreamCross };

// Lane centres across the road (internal/layout.h): the route drives the right lane's
// centre; the oncoming lane lies between the centre line (1.81 m) and the left parking
// lane (2.5 m wide at the left curb).
constexpr double kOncomingLaneM = (1.81 + internal::kCurbLeftM - 2.5) / 2;

// A car of overall size L x W x H: the body below the beltline, the cabin set back, wheels.
AgentPrototype Car(double L, double W, double H, int material) {
  AgentPrototype p{AgentKind::kCar, {L, W, H}, {}};
  const double clearance = 0.3, belt = clearance + 0.55 * (H - clearance);
  p.parts.push_back({{0, 0, clearance}, {L, W, belt - clearance}, material});
  p.parts.push_back({{-0.1 * L, 0, belt}, {0.55 * L, W - 0.15, H - belt}, material});
  const int tyre = material == kMatCarLight ? kMatCarDark : material;
  for (double x : {-0.32, 0.32})
    for (double y : {-0.5, 0.5}) p.parts.push_back({{x * L, y * (W - 0.25), 0}, {0.65, 0.22, 0.65}, tyre});
  return p;
}

// A walking adult of height H: legs, torso, head.
AgentPrototype Pedestrian(double H) {
  AgentPrototype p{AgentKind::kPedestrian, {0.3, 0.46, H}, {}};
  p.parts.push_back({{0, 0, 0}, {0.25, 0.34, 0.47 * H}, kMatClothing});
  p.parts.push_back({{0, 0, 0.47 * H}, {0.28, 0.46, 0.35 * H}, kMatClothing});
  p.parts.push_back({{0, 0, 0.82 * H}, {0.2, 0.18, 0.18 * H}, kMatClothing});
  return p;
}

// A bicycle (1.75 m, 700c wheels of 0.7 m, 0.6 m handlebar) with its rider, 1.75 m tall.
AgentPrototype Cyclist() {
  AgentPrototype p{AgentKind::kCyclist, {1.75, 0.6, 1.78}, {}};
  for (double x : {-0.52, 0.52}) p.parts.push_back({{x, 0, 0}, {0.7, 0.04, 0.7}, kMatSpokedWheel});
  p.parts.push_back({{0, 0, 0.4}, {1.0, 0.06, 0.35}, kMatBicycle});
  p.parts.push_back({{0.45, 0, 0.98}, {0.06, 0.6, 0.05}, kMatBicycle});
  p.parts.push_back({{-0.1, 0, 0.45}, {0.3, 0.3, 0.55}, kMatClothing});
  p.parts.push_back({{0.0, 0, 1.0}, {0.5, 0.4, 0.55}, kMatClothing});
  p.parts.push_back({{0.1, 0, 1.55}, {0.2, 0.18, 0.23}, kMatClothing});
  return p;
}

// Prototype indices: cars 0-5 (sedan and SUV in three colours), pedestrians 6-7, cyclist 8.
constexpr int kCarPrototypes = 6;
constexpr int kPedestrianPrototypes[2] = {6, 7};
constexpr int kCyclistPrototype = 8;

// A draw from the shifted exponential headway distribution.
double Headway(Rng& rng, double mean_s, double min_s) {
  return min_s + rng.Exponential(1.0 / std::max(0.1, mean_s - min_s));
}

// The ego's speed over the first (last) 2 s of its drive: how it is extrapolated beyond.
double EgoEndSpeed(const std::vector<double>& t, const std::vector<double>& s, bool at_end) {
  const size_t n = t.size();
  size_t i = at_end ? n - 1 : 0, j = i;
  while (at_end ? (j > 0 && t[i] - t[j] < 2.0) : (j + 1 < n && t[j] - t[i] < 2.0)) j += at_end ? -1 : 1;
  const double dt = std::abs(t[i] - t[j]);
  return dt > 0 ? std::abs(s[i] - s[j]) / dt : 0.0;
}

int CarPrototype(Rng& rng) {
  // Colours as the parked cars (35 % dark, 35 % mid, 30 % light); one in three an SUV.
  const double c = rng.Uniform();
  const int colour = c < 0.35 ? 0 : c < 0.7 ? 1 : 2;
  return colour * 2 + (rng.Bernoulli(1.0 / 3.0) ? 1 : 0);
}

}  // namespace

const std::vector<AgentPrototype>& Traffic::prototypes() const {
  // Sedan 4.5 x 1.8 x 1.5 m (e.g. a Toyota Corolla: 4.63 x 1.78 x 1.44); compact SUV
  // 4.65 x 1.86 x 1.70 (Toyota RAV4 4.60 x 1.85 x 1.69, Honda CR-V 4.69 x 1.87 x 1.69).
  // Adult heights 1.62 / 1.75 m: Canadian women / men (Statistics Canada, Canadian Health
  // Measures Survey 2007-2009).
  static const std::vector<AgentPrototype> table = [] {
    std::vector<AgentPrototype> t;
    for (int m : {kMatCarDark, kMatCarMid, kMatCarLight}) {
      t.push_back(Car(4.5, 1.8, 1.5, m));
      t.push_back(Car(4.65, 1.86, 1.70, m));
    }
    t.push_back(Pedestrian(1.62));
    t.push_back(Pedestrian(1.75));
    t.push_back(Cyclist());
    return t;
  }();
  return table;
}

Result<std::unique_ptr<Traffic>> Traffic::Generate(const World& world, const TrafficConfig& c,
                                                   std::span<const EgoSample> ego,
                                                   double t_begin_s, double t_end_s,
                                                   uint64_t seed) {
  if (!(t_end_s > t_begin_s)) return Error{"sim/traffic: the time span is empty"};
  if (!(c.flow_veh_per_h >= 0 && c.flow_veh_per_h <= 3600.0 / std::max(0.5, c.min_headway_s)))
    return Error{"sim/traffic: flow_veh_per_h must be in [0, 3600 / min_headway_s]"};
  if (!(c.min_headway_s >= 0.5)) return Error{"sim/traffic: min_headway_s must be >= 0.5"};
  if (!(c.speed_limit_mps > 0 && c.speed_limit_mps < 60)) return Error{"sim/traffic: speed_limit_mps must be in (0, 60)"};
  if (!(c.jam_spacing_m >= 5.5)) return Error{"sim/traffic: jam_spacing_m must be >= 5.5 (a car and a gap)"};
  if (!(c.pedestrians_per_h >= 0 && c.cyclists_per_h >= 0)) return Error{"sim/traffic: negative volume"};
  if (!(c.cross_flow_veh_per_h >= 0 && c.cross_flow_veh_per_h <= 3600.0 / std::max(0.5, c.min_headway_s)))
    return Error{"sim/traffic: cross_flow_veh_per_h must be in [0, 3600 / min_headway_s]"};
  if (!(c.cross_speed_mps > 0 && c.cross_speed_mps < 40)) return Error{"sim/traffic: cross_speed_mps must be in (0, 40)"};
  if (!(c.critical_headway_s > 0 && c.follow_up_headway_s > 0))
    return Error{"sim/traffic: critical_headway_s and follow_up_headway_s must be > 0"};
  if (!(c.start_accel_mps2 > 0 && c.stop_decel_mps2 > 0))
    return Error{"sim/traffic: start_accel_mps2 and stop_decel_mps2 must be > 0"};
  std::unique_ptr<Traffic> traffic(new Traffic(world));
  Traffic& T = *traffic;
  T.t_begin_s_ = t_begin_s;  // free agents' s0_m are their positions at t_begin
  T.config_ = c;
  T.cross_length_m_ = world.cross_street_length_m();
  auto geometry = BuildTrafficGeometry(T.prototypes());
  if (!geometry) return geometry.error();
  T.geometry_ = std::move(*geometry);
  T.road_length_m_ = world.road_length_m();
  const double L = T.road_length_m_, D = t_end_s - t_begin_s;

  // The ego's arc length along the road, kept monotone (a queue must never run into it).
  for (const EgoSample& e : ego) {
    const auto s = world.RoadArcLength(e.position_local.head<2>(), 12.0);
    if (!s) continue;
    if (!T.ego_t_s_.empty() && e.t_s <= T.ego_t_s_.back()) continue;
    T.ego_t_s_.push_back(e.t_s);
    T.ego_s_m_.push_back(T.ego_s_m_.empty() ? *s : std::max(*s, T.ego_s_m_.back()));
  }
  if (T.ego_t_s_.size() < 2) return Error{"sim/traffic: the drive does not follow the world's road"};

  const double mean_headway = c.flow_veh_per_h > 0 ? 3600.0 / c.flow_veh_per_h : 1e30;
  // Oncoming lane: a free stream at one speed (no overtaking in one lane), placed at
  // t_begin over every position that reaches the road during the span.
  if (c.flow_veh_per_h > 0) {
    Rng rng(HashSeed({seed, kStreamOncoming}));
    const double v = c.speed_limit_mps * rng.Uniform(0.9, 1.1);
    for (double s = -30.0 + rng.Uniform(0, v * mean_headway); s < L + v * D + 30.0;
         s += v * Headway(rng, mean_headway, c.min_headway_s)) {
      Agent a{AgentKind::kCar, CarPrototype(rng), -1, kOncomingLaneM + rng.Uniform(-0.25, 0.25)};
      a.s0_m = s;
      a.speed_mps = v;
      T.agents_.push_back(a);
    }
    // The ego's lane: a platoon ahead of it and one behind, each car following the one in
    // front by Newell's model (its trajectory shifted by the headway in time and the jam
    // spacing in space), so they drive the ego's speeds and queue with it at its stops.
    Rng lane(HashSeed({seed, kStreamLane}));
    for (int dir : {1, -1}) {
      double shift_t = 0;
      for (int k = 1; k < 400; ++k) {
        shift_t += Headway(lane, mean_headway, c.min_headway_s);
        Agent a{AgentKind::kCar, CarPrototype(lane), 1, lane.Uniform(-0.25, 0.25)};
        a.follows_ego = true;
        a.time_shift_s = dir * shift_t;
        a.space_shift_m = dir * k * c.jam_spacing_m;
        if (dir > 0 && T.ArcLengthAt(a, t_begin_s) > L + 10.0) break;
        if (dir < 0 && T.ArcLengthAt(a, t_end_s) < -10.0) break;
        T.agents_.push_back(a);
      }
    }
  }
  // Sidewalks: pedestrians and cyclists in both directions, Poisson along the sidewalk at
  // the density flow / speed, each at its own speed, keeping to their right.
  const double sidewalk_centre[2] = {-(internal::kCurbRightM + internal::kSidewalkWidthM / 2),
                                     internal::kCurbLeftM + internal::kSidewalkWidthM / 2};
  struct Kind {
    AgentKind kind;
    double per_h, speed, sigma, min_speed, keep_m;
    uint64_t stream;
  };
  const Kind kinds[2] = {{AgentKind::kPedestrian, c.pedestrians_per_h, 1.34, 0.2, 0.8, 0.6, kStreamWalkers},
                         {AgentKind::kCyclist, c.cyclists_per_h, 4.5, 1.0, 2.5, 0.1, kStreamCyclists}};
  for (const Kind& k : kinds) {
    if (k.per_h <= 0) continue;
    for (int side = 0; side < 2; ++side) {
      for (int dir : {1, -1}) {
        Rng rng(HashSeed({seed, k.stream, uint64_t(side), uint64_t(dir + 1)}));
        const double per_m = k.per_h / 2 / 3600.0 / k.speed;
        const double reach = (k.speed + 3 * k.sigma) * D + 10.0;
        for (double s = -reach + rng.Exponential(per_m); s < L + reach; s += rng.Exponential(per_m)) {
          const double v = std::max(k.min_speed, k.speed + k.sigma * rng.Normal());
          const int proto = k.kind == AgentKind::kCyclist ? kCyclistPrototype
                                                          : kPedestrianPrototypes[rng.Bernoulli(0.5) ? 1 : 0];
          // Keep right: walking along +s the right hand is -u.
          const double u = sidewalk_centre[side] - dir * (k.keep_m + rng.Uniform(-0.3, 0.3));
          Agent a{k.kind, proto, dir, u};
          a.s0_m = s;
          a.speed_mps = v;
          T.agents_.push_back(a);
        }
      }
    }
  }
  T.GenerateCrossTraffic(seed, t_begin_s, t_end_s);
  return traffic;
}

void Traffic::GenerateCrossTraffic(uint64_t seed, double t_begin_s, double t_end_s) {
  const std::vector<double>& cross = world_.cross_street_s_m();
  const TrafficConfig& c = config_;
  if (cross.empty() || c.cross_flow_veh_per_h <= 0) return;
  const double U = cross_length_m_, v = c.cross_speed_mps;
  const double brake_m = v * v / (2 * c.stop_decel_mps2);
  const double mean_headway = 3600.0 / c.cross_flow_veh_per_h;
  // Where a crossing car stands: behind the crosswalk (the road's sidewalk) and half a car.
  const double line_u[2] = {internal::kCurbRightM + internal::kSidewalkWidthM + 0.5 + 2.3,
                            internal::kCurbLeftM + internal::kSidewalkWidthM + 0.5 + 2.3};
  const double lane_m = World::CrossPavementHalfWidthM() / 2;
  const size_t road_agents = agents_.size();
  for (size_t ci = 0; ci < cross.size(); ++ci) {
    // When the road's cars (the ego, its lane's platoon, the oncoming lane) occupy the
    // crossing: the cross street's pavement plus half a car length either side.
    const double zone = World::CrossPavementHalfWidthM() + 2.5;
    const double lo = cross[ci] - zone, hi = cross[ci] + zone;
    std::vector<std::pair<double, double>> busy;
    auto ego_lane = [&](double time_shift, double space_shift) {
      busy.push_back({EgoTimeAt(lo - space_shift) - time_shift, EgoTimeAt(hi - space_shift) - time_shift});
    };
    ego_lane(0, 0);
    for (size_t k = 0; k < road_agents; ++k) {
      const Agent& a = agents_[k];
      if (a.kind != AgentKind::kCar) continue;
      if (a.follows_ego) {
        ego_lane(a.time_shift_s, a.space_shift_m);
      } else {
        const double t_lo = t_begin_s_ + a.direction * (lo - a.s0_m) / a.speed_mps;
        const double t_hi = t_begin_s_ + a.direction * (hi - a.s0_m) / a.speed_mps;
        busy.push_back({std::min(t_lo, t_hi), std::max(t_lo, t_hi)});
      }
    }
    std::sort(busy.begin(), busy.end());
    // The earliest t' >= t with the crossing free over [t', t' + need].
    auto clear_from = [&](double t, double need) {
      for (const auto& [b0, b1] : busy) {
        if (b1 < t) continue;
        if (b0 > t + need) break;
        t = b1;
      }
      return t;
    };
    for (int dir : {1, -1}) {
      Rng rng(HashSeed({seed, kStreamCross, uint64_t(ci), uint64_t(dir + 1)}));
      const double line = dir > 0 ? line_u[0] : line_u[1];
      std::vector<double> departs;  // of the cars ahead on this approach
      const double first = t_begin_s - 2 * U / v - 60.0;
      for (double te = first + rng.Exponential(1.0 / mean_headway); te < t_end_s;
           te += Headway(rng, mean_headway, c.min_headway_s)) {
        Agent a{AgentKind::kCar, CarPrototype(rng), dir, dir * lane_m};
        a.cross_street = int(ci);
        a.speed_mps = v;
        a.enter_t_s = te;
        // Its place in the queue: the cars ahead still standing when it gets there.
        int q = 0;
        double arrive = 0;
        for (int iter = 0; iter < 64; ++iter) {
          const double x_stop = U - (line + q * c.jam_spacing_m);
          arrive = te + (x_stop - brake_m) / v + v / c.stop_decel_mps2;
          const int standing = int(std::count_if(departs.begin(), departs.end(), [&](double d) { return d > arrive; }));
          if (standing <= q) break;
          q = standing;
        }
        // A queue reaching back past where it could brake from its speed: it turns away.
        if (U - (line + q * c.jam_spacing_m) < brake_m) continue;
        a.stop_u_m = line + q * c.jam_spacing_m;
        a.arrive_t_s = arrive;
        const double reach_s = std::sqrt(2 * q * c.jam_spacing_m / c.start_accel_mps2);
        double t = arrive + 2.0;  // a full stop
        if (!departs.empty()) t = std::max(t, departs.back() + c.follow_up_headway_s);
        a.depart_t_s = clear_from(t, c.critical_headway_s + reach_s);
        departs.push_back(a.depart_t_s);
        agents_.push_back(a);
      }
    }
  }
}

std::pair<double, double> Traffic::CrossMotion(const Agent& a, double t_s) const {
  const double v = a.speed_mps, acc = config_.start_accel_mps2, dec = config_.stop_decel_mps2;
  const double x_stop = cross_length_m_ - a.stop_u_m;
  if (t_s <= a.arrive_t_s) {
    const double tau = a.arrive_t_s - t_s;  // until it stands
    if (tau <= v / dec) return {x_stop - 0.5 * dec * tau * tau, dec * tau};
    return {x_stop - v * v / (2 * dec) - v * (tau - v / dec), v};
  }
  if (t_s <= a.depart_t_s) return {x_stop, 0.0};
  const double d = t_s - a.depart_t_s;
  if (d <= v / acc) return {x_stop + 0.5 * acc * d * d, acc * d};
  return {x_stop + v * v / (2 * acc) + v * (d - v / acc), v};
}

double Traffic::EgoTimeAt(double s_m) const {
  const auto& t = ego_t_s_;
  const auto& s = ego_s_m_;
  if (s_m <= s.front()) {
    const double v = EgoEndSpeed(t, s, false);
    return v > 0 ? t.front() - (s.front() - s_m) / v : -std::numeric_limits<double>::infinity();
  }
  if (s_m > s.back()) {
    const double v = EgoEndSpeed(t, s, true);
    return v > 0 ? t.back() + (s_m - s.back()) / v : std::numeric_limits<double>::infinity();
  }
  const size_t k = size_t(std::lower_bound(s.begin(), s.end(), s_m) - s.begin());  // s[k] >= s_m
  const double u = (s_m - s[k - 1]) / (s[k] - s[k - 1]);
  return t[k - 1] + u * (t[k] - t[k - 1]);
}

double Traffic::EgoArcLength(double t_s) const {
  const auto& t = ego_t_s_;
  const auto& s = ego_s_m_;
  // Beyond the drive: on at the speed of its last (first) 2 s, never backwards.
  if (t_s <= t.front()) return s.front() - EgoEndSpeed(t, s, false) * (t.front() - t_s);
  if (t_s >= t.back()) return s.back() + EgoEndSpeed(t, s, true) * (t_s - t.back());
  const size_t k = size_t(std::upper_bound(t.begin(), t.end(), t_s) - t.begin());
  const double u = (t_s - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - u) * s[k - 1] + u * s[k];
}

double Traffic::ArcLengthAt(const Agent& a, double t_s) const {
  if (a.cross_street >= 0) return world_.cross_street_s_m()[size_t(a.cross_street)];
  if (a.follows_ego) return EgoArcLength(t_s + a.time_shift_s) + a.space_shift_m;
  return a.s0_m + a.direction * a.speed_mps * (t_s - t_begin_s_);
}

bool Traffic::OnRoad(const Agent& a, double t_s) const {
  if (a.cross_street >= 0) {
    const double x = CrossMotion(a, t_s).first;
    return x >= 0 && x <= 2 * cross_length_m_;
  }
  const double s = ArcLengthAt(a, t_s);
  return s >= 0 && s <= road_length_m_;
}

AgentState Traffic::StateAt(const Agent& a, double t_s) const {
  if (a.cross_street >= 0) {
    AgentState st;
    st.s_m = world_.cross_street_s_m()[size_t(a.cross_street)];
    const RoadFrame f = world_.RoadAt(st.s_m);
    const auto [x, speed] = CrossMotion(a, t_s);
    const Eigen::Vector2d heading = a.direction * f.left;
    const Eigen::Vector2d p = f.point + a.direction * (x - cross_length_m_) * f.left + a.lateral_m * f.tangent;
    st.position_local = Eigen::Vector3d(p.x(), p.y(), world_.GroundZ(p.x(), p.y()));
    const Eigen::Vector3d xh(heading.x(), heading.y(), 0), z(0, 0, 1);
    st.R_local_agent.col(0) = xh;
    st.R_local_agent.col(1) = z.cross(xh);
    st.R_local_agent.col(2) = z;
    st.velocity_local = speed * xh;
    return st;
  }
  const int proto = a.prototype;
  const bool sidewalk = prototypes()[size_t(proto)].kind != AgentKind::kCar;
  auto place = [&](double s) {
    const RoadFrame f = world_.RoadAt(s);
    const Eigen::Vector2d p = f.point + a.lateral_m * f.left;
    return std::pair{Eigen::Vector3d(p.x(), p.y(), f.ground_z + (sidewalk ? internal::kCurbHeightM : 0.0)),
                     Eigen::Vector2d(a.direction * f.tangent)};
  };
  AgentState st;
  st.s_m = ArcLengthAt(a, t_s);
  const auto [p, heading] = place(st.s_m);
  st.position_local = p;
  const Eigen::Vector3d x(heading.x(), heading.y(), 0), z(0, 0, 1);
  st.R_local_agent.col(0) = x;
  st.R_local_agent.col(1) = z.cross(x);
  st.R_local_agent.col(2) = z;
  // Velocity: the derivative of the placed position (lane offsets on curves included).
  constexpr double h = 0.005;
  st.velocity_local = (place(ArcLengthAt(a, t_s + h)).first - place(ArcLengthAt(a, t_s - h)).first) / (2 * h);
  return st;
}

}  // namespace whiteout::sim
