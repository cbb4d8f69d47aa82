#include "sim/world/traffic.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "sim/world/materials.h"
#include "sim/world/sweep_scene.h"

namespace whiteout::sim {
namespace {

// A straight street along +x, 400 m; the ego drives its right lane at 10 m/s from x = 20,
// stops from t = 10 s to t = 20 s (a red light), then drives on.
constexpr double kSensorHeightM = 2.0;

std::unique_ptr<World> StraightWorld() {
  WorldConfig c;
  for (int i = 0; i <= 200; ++i) c.centerline_enu.push_back(Eigen::Vector3d(2.0 * i, 0, kSensorHeightM));
  c.origin_enu = Eigen::Vector3d::Zero();
  c.seed = 3;
  auto w = World::Build(c);
  REQUIRE_MESSAGE(w.ok(), (w.ok() ? "" : w.error().message));
  return std::move(w).value();
}

double EgoX(double t) {
  if (t < 10) return 20 + 10 * t;
  if (t < 20) return 120;
  return 120 + 10 * (t - 20);
}

std::vector<EgoSample> Ego() {
  std::vector<EgoSample> e;
  for (double t = 0; t <= 30.0 + 1e-9; t += 0.1) e.push_back({t, Eigen::Vector3d(EgoX(t), 0, kSensorHeightM)});
  return e;
}

std::unique_ptr<Traffic> Make(const World& w, uint64_t seed, TrafficConfig c = {}) {
  const auto ego = Ego();
  auto t = Traffic::Generate(w, c, ego, 0.0, 30.0, seed);
  REQUIRE_MESSAGE(t.ok(), (t.ok() ? "" : t.error().message));
  return std::move(t).value();
}

TEST_CASE("traffic: oncoming cars drive the left lane against the road at the stream's speed") {
  const auto world = StraightWorld();
  const auto traffic = Make(*world, 1);
  int oncoming = 0, lane = 0, walkers = 0, cyclists = 0;
  for (const Agent& a : traffic->agents()) {
    if (!traffic->OnRoad(a, 5.0) || !traffic->OnRoad(a, 6.0)) continue;  // not on this road now
    const AgentState s0 = traffic->StateAt(a, 5.0), s1 = traffic->StateAt(a, 6.0);
    if (a.kind == AgentKind::kCar && !a.follows_ego) {
      ++oncoming;
      // 1 s later: 45-55 km/h towards -x, on the lane between the centre line and parking.
      const double dx = s1.position_local.x() - s0.position_local.x();
      CHECK(dx < -0.9 * 50 / 3.6);
      CHECK(dx > -1.1 * 50 / 3.6);
      CHECK(s0.position_local.y() > 1.81 + 0.9);
      CHECK(s0.position_local.y() < 7.8 - 2.5 - 0.9);
      CHECK(s0.velocity_local.x() == doctest::Approx(dx).epsilon(1e-3));
      CHECK(s0.R_local_agent(0, 0) == doctest::Approx(-1.0));  // facing -x
    } else if (a.kind == AgentKind::kCar) {
      ++lane;
      CHECK(std::abs(s0.position_local.y()) < 0.3);
    } else {
      (a.kind == AgentKind::kPedestrian ? walkers : cyclists)++;
      const double y = std::abs(s0.position_local.y() - (s0.position_local.y() > 0 ? 9.55 : -6.05));
      CHECK(y < 1.75);  // on the sidewalk
      const double v = (s1.position_local - s0.position_local).norm();
      CHECK(v > (a.kind == AgentKind::kPedestrian ? 0.79 : 2.49));
      CHECK(v < (a.kind == AgentKind::kPedestrian ? 2.5 : 9.0));
    }
  }
  MESSAGE(oncoming << " oncoming, " << lane << " in the ego's lane, " << walkers << " walkers, " << cyclists
                   << " cyclists");
  // 500 veh/h at ~14 m/s: a car every ~100 m, ~4 on the 400 m road at once.
  CHECK(oncoming >= 2);
  CHECK(oncoming <= 20);
  CHECK(lane >= 1);
  CHECK(walkers >= 1);
}

TEST_CASE("traffic: the ego's lane queues with it at its stop and never runs into it") {
  const auto world = StraightWorld();
  const auto traffic = Make(*world, 2);
  const double jam = TrafficConfig{}.jam_spacing_m;
  int queued = 0;
  for (const Agent& a : traffic->agents()) {
    if (!a.follows_ego) continue;
    for (double t = 0; t <= 30; t += 0.05) {
      const double gap = traffic->ArcLengthAt(a, t) - traffic->EgoArcLength(t);
      // Leaders stay ahead, followers behind, at least the jam spacing (front to front).
      if (a.space_shift_m > 0) CHECK(gap >= jam - 1e-6);
      else CHECK(gap <= -jam + 1e-6);
    }
    // Queued behind the ego at the light: standing, 7 m per car.
    if (a.space_shift_m < 0 && a.time_shift_s > -9.0) {
      const double s15 = traffic->ArcLengthAt(a, 19.9), s16 = traffic->ArcLengthAt(a, 19.95);
      CHECK(s15 == doctest::Approx(s16));
      CHECK(traffic->EgoArcLength(19.9) - s15 == doctest::Approx(-a.space_shift_m));
      ++queued;
    }
  }
  MESSAGE(queued << " cars queued behind the ego at its stop");
}

TEST_CASE("traffic: deterministic from the seed") {
  const auto world = StraightWorld();
  const auto a = Make(*world, 7), b = Make(*world, 7), c = Make(*world, 8);
  REQUIRE(a->agents().size() == b->agents().size());
  for (size_t i = 0; i < a->agents().size(); ++i) {
    CHECK(a->StateAt(a->agents()[i], 12.3).position_local == b->StateAt(b->agents()[i], 12.3).position_local);
  }
  bool differs = a->agents().size() != c->agents().size();
  for (size_t i = 0; !differs && i < a->agents().size(); ++i)
    differs = a->StateAt(a->agents()[i], 12.3).position_local != c->StateAt(c->agents()[i], 12.3).position_local;
  CHECK(differs);
}

TEST_CASE("sweep scene: a ray meets a moving car where the car is at the ray's own time") {
  const auto world = StraightWorld();
  TrafficConfig only_cars;
  only_cars.pedestrians_per_h = only_cars.cyclists_per_h = 0;
  const auto traffic = Make(*world, 4, only_cars);
  // An oncoming car well inside the road at t = 5 s.
  const Agent* car = nullptr;
  for (const Agent& a : traffic->agents()) {
    if (a.kind != AgentKind::kCar || a.follows_ego) continue;
    const double s = traffic->ArcLengthAt(a, 5.0);
    if (s > 150 && s < 300) car = &a;
  }
  REQUIRE(car != nullptr);
  const double t0 = 5.0, t1 = 5.1;
  const AgentState at0 = traffic->StateAt(*car, t0);
  const SweepScene scene(*world, traffic.get(), t0, t1, at0.position_local, 200.0);
  CHECK(scene.num_moving() >= 1);
  // From the centre line (clear of the ego lane's cars), 0.8 m up, look across at the point 0.6 m ahead of the car's
  // front bumper (it drives towards -x) at t0: empty at t0, the car's side 0.1 s later
  // (it moved 1.25-1.53 m towards -x).
  const double length = traffic->prototypes()[size_t(car->prototype)].size_m.x();
  const Eigen::Vector3f target(float(at0.position_local.x() - length / 2 - 0.6), float(at0.position_local.y()),
                               float(at0.position_local.z() + 0.8));
  const Eigen::Vector3f origin(target.x(), 1.9f, target.z());
  const Eigen::Vector3f dir = (target - origin).normalized();
  const auto before = scene.FirstHit(origin, dir, 0.1f, 20.f, t0);
  const auto after = scene.FirstHit(origin, dir, 0.1f, 20.f, t1);
  REQUIRE(after.has_value());
  CHECK(after->agent == int(car - traffic->agents().data()));
  CHECK(after->geometry_id == kMovingObject);
  // The car's near side, at its lateral place.
  const double half_width = traffic->prototypes()[size_t(car->prototype)].size_m.y() / 2;
  CHECK(after->range_m == doctest::Approx(at0.position_local.y() - half_width - 1.9).epsilon(0.02));
  CHECK(after->velocity_local.x() < -12.0f);
  CHECK(std::abs(after->normal_local.y() + 1.0f) < 0.01f);  // the side faces the ray
  CHECK((!before || before->agent < 0));
  // Through the packet path too, and the static world is unchanged without traffic.
  std::array<Eigen::Vector3f, 3> dirs = {dir, Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(1, 0, 0)};
  std::array<std::optional<SurfaceHit>, 3> out;
  scene.FirstHitPacket(origin, dirs, 0.1f, 200.f, t1, out);
  REQUIRE(out[0].has_value());
  CHECK(out[0]->agent == after->agent);
  CHECK(out[0]->range_m == doctest::Approx(after->range_m).epsilon(1e-4));
  const SweepScene still(*world, nullptr, t0, t1, at0.position_local, 200.0);
  for (size_t i = 1; i < dirs.size(); ++i) {
    const auto a = world->FirstHit(origin, dirs[i], 0.1f, 200.f);
    const auto b = still.FirstHit(origin, dirs[i], 0.1f, 200.f, t1);
    REQUIRE(a.has_value() == b.has_value());
    if (a) CHECK(a->range_m == b->range_m);
  }
}

TEST_CASE("traffic: cars cross at the cross streets, stopping first and never into the ego's path") {
  WorldConfig wc;
  for (int i = 0; i <= 400; ++i) wc.centerline_enu.push_back(Eigen::Vector3d(2.0 * i, 0, kSensorHeightM));
  wc.origin_enu = Eigen::Vector3d::Zero();
  wc.seed = 5;
  wc.cross_streets = true;
  auto built = World::Build(wc);
  REQUIRE(built.ok());
  const World& world = **built;
  REQUIRE(!world.cross_street_s_m().empty());
  // The ego at 10 m/s along the whole street, no stop: the cross cars wait for it to pass.
  std::vector<EgoSample> ego;
  for (double t = 0; t <= 80.0 + 1e-9; t += 0.1) ego.push_back({t, Eigen::Vector3d(10.0 * t, 0, kSensorHeightM)});
  TrafficConfig config;
  config.cross_flow_veh_per_h = 600;  // busy, so that queues form
  auto generated = Traffic::Generate(world, config, ego, 0.0, 80.0, 9);
  REQUIRE(generated.ok());
  const Traffic& traffic = **generated;
  int crossing = 0, queued = 0, seen_crossing = 0;
  for (const Agent& a : traffic.agents()) {
    if (a.cross_street < 0) continue;
    ++crossing;
    const double s = world.cross_street_s_m()[size_t(a.cross_street)];
    CHECK(a.depart_t_s >= a.arrive_t_s + 2.0);  // a full stop
    if (a.stop_u_m > 15.0) ++queued;
    // Standing: at rest, on its approach side, behind the road's sidewalk, in its lane.
    const double t_stand = 0.5 * (a.arrive_t_s + a.depart_t_s);
    if (t_stand > 0 && t_stand < 80) {
      const AgentState st = traffic.StateAt(a, t_stand);
      CHECK(st.velocity_local.norm() < 1e-9);
      const double y = st.position_local.y();
      CHECK(-a.direction * y >= 4.3 + 3.5);
      CHECK(st.position_local.x() - s == doctest::Approx(a.direction * World::CrossPavementHalfWidthM() / 2));
    }
    // Crossing the road (|y| within the carriageway and sidewalks): the ego is not in the
    // crossing then; the velocity is the derivative of the position.
    for (double t = std::max(0.0, a.depart_t_s); t < std::min(80.0, a.depart_t_s + 30.0); t += 0.1) {
      if (!traffic.OnRoad(a, t)) continue;
      const AgentState st = traffic.StateAt(a, t);
      const double y = st.position_local.y();
      if (y < -4.3 || y > 7.8) continue;
      ++seen_crossing;
      const double ego_x = traffic.EgoArcLength(t);
      CHECK(std::abs(ego_x - s) > World::CrossPavementHalfWidthM() + 2.5);
      const AgentState later = traffic.StateAt(a, t + 0.01), earlier = traffic.StateAt(a, t - 0.01);
      const Eigen::Vector3d v = (later.position_local - earlier.position_local) / 0.02;
      CHECK((v.head<2>() - st.velocity_local.head<2>()).norm() < 0.05);
      CHECK(st.R_local_agent(1, 0) == doctest::Approx(a.direction));  // heading across (+-y)
    }
  }
  MESSAGE(crossing << " cross cars, " << queued << " queued behind another, " << seen_crossing
                   << " samples on the road");
  CHECK(crossing > 20);
  CHECK(queued > 0);
  CHECK(seen_crossing > 50);
}

}  // namespace
}  // namespace whiteout::sim
