#include "sim/world/internal/layout.h"

#include "sim/world/internal/cross_streets.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "sim/world/materials.h"
#include "sim/world/random.h"

namespace whiteout::sim::internal {
namespace {

enum class Zone { kCommercial, kResidential, kPark, kOpen };

// Stream ids so every generator draws from its own sequence.
enum Stream : uint64_t {
  kStreamZone = 1,
  kStreamBuildings,
  kStreamYard,
  kStreamTrees,
  kStreamPark,
  kStreamSidewalk,
  kStreamCars,
  kStreamAdded,
  kStreamRemoved,
  kStreamSnow,
  kStreamTerrain,
  kStreamHinterland,
};

double CurbM(int side) { return side > 0 ? kCurbLeftM : kCurbRightM; }

// Smooth value noise in [-1, 1] on a lattice of `cell` metres.
double ValueNoise2(uint64_t seed, double x, double y, double cell) {
  const double fx = x / cell, fy = y / cell;
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const double tx = fx - x0, ty = fy - y0;
  auto corner = [&](double cx, double cy) {
    const uint64_t h = HashSeed({seed, static_cast<uint64_t>(static_cast<int64_t>(cx)),
                                 static_cast<uint64_t>(static_cast<int64_t>(cy))});
    return static_cast<double>(h >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double sx = smooth(tx), sy = smooth(ty);
  const double a = corner(x0, y0) * (1 - sx) + corner(x0 + 1, y0) * sx;
  const double b = corner(x0, y0 + 1) * (1 - sx) + corner(x0 + 1, y0 + 1) * sx;
  return a * (1 - sy) + b * sy;
}

class LayoutBuilder {
 public:
  LayoutBuilder(const RouteFrame& route, const WorldConfig& config, const std::vector<double>& cross_s_m,
                MeshBuilder& mesh, std::vector<WorldObject>& objects)
      : route_(route), config_(config), cross_(cross_s_m), mesh_(mesh), objects_(objects) {}

  Status Run() {
    Road();
    if (Status st = Terrain(); !st.ok()) return st;
    CrossStreets();
    for (const BoxSpec& b : config_.extra_boxes) {
      if (b.material_id < 0 || b.material_id >= kNumMaterials) {
        return Error{"sim/world: extra box material " + std::to_string(b.material_id) +
                     " is not in the material table"};
      }
      NewObject(ObjectKind::kStructure);
      mesh_.AddBox(b.material_id, b.base_center_local,
                   Eigen::Vector2d(std::cos(b.yaw_rad), std::sin(b.yaw_rad)), b.size_m.x(),
                   b.size_m.y(), b.size_m.z());
    }
    if (!config_.populate) return Ok{};
    for (int side : {-1, 1}) {
      Buildings(side);
      Yard(side);
      StreetTrees(side);
      ParkTrees(side);
      Sidewalk(side);
      ParkedCars(side);
      if (config_.change_seed != 0) AddedStructures(side);
      if (config_.season == Season::kWinter) Snowbanks(side);
      Hinterland(side);
    }
    return Ok{};
  }

 private:
  bool winter() const { return config_.season == Season::kWinter; }
  // An object spanning [s0, s1] along the road would stand in a cross street (margin_m more).
  bool Crossing(double s0, double s1, double margin_m) const { return NearCrossStreet(cross_, s0, s1, margin_m); }
  // Within a cross street's pavement and its corners (a 3 m curb radius): sidewalks and
  // curbs give way to the road surface, snowbanks are ploughed away.
  static constexpr double kCornerMarginM = kCrossPavementHalfM + 3.0 - kCrossAllowanceHalfM;
  uint64_t side_key(int side) const { return side > 0 ? 1u : 2u; }

  uint32_t NewObject(ObjectKind kind) {
    objects_.push_back({kind, Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()});
    const uint32_t id = static_cast<uint32_t>(objects_.size() - 1);
    mesh_.SetObject(id);
    return id;
  }

  Zone ZoneAt(int side, double s) const {
    const uint64_t h = HashSeed({config_.seed, kStreamZone, side_key(side),
                                 static_cast<uint64_t>(std::max(0.0, s) / 220.0)});
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
    if (u < 0.30) return Zone::kCommercial;
    if (u < 0.70) return Zone::kResidential;
    if (u < 0.85) return Zone::kPark;
    return Zone::kOpen;
  }

  // With a change seed, each permanent object is removed with probability p (drawn from
  // its own counter, so the rest of the layout is untouched).
  bool Removed(uint64_t stream, int side, uint64_t counter, double p) const {
    if (config_.change_seed == 0) return false;
    Rng r(HashSeed({config_.seed, config_.change_seed, kStreamRemoved, stream,
                    side_key(side), counter}));
    return r.Bernoulli(p);
  }

  // True if every point keeps at least min_m from the route (rejects objects that a
  // tight curve or another pass of the route would put on the road).
  bool Clear(const std::vector<Eigen::Vector2d>& pts, double min_m) const {
    for (const auto& p : pts) {
      if (route_.DistanceToRoute(p, min_m + 1.0) < min_m) return false;
    }
    return true;
  }

  // Footprint corners (and edge midpoints) of a box centred at c, axes t / n.
  static std::vector<Eigen::Vector2d> Footprint(const Eigen::Vector2d& c, const Eigen::Vector2d& t,
                                                double length, double width) {
    const Eigen::Vector2d n(-t.y(), t.x());
    std::vector<Eigen::Vector2d> out;
    for (double i : {-0.5, 0.0, 0.5}) {
      for (double j : {-0.5, 0.0, 0.5}) {
        if (i == 0.0 && j == 0.0) continue;
        out.push_back(c + i * length * t + j * width * n);
      }
    }
    return out;
  }

  // ---- road surface: a ribbon of strips following the route ----
  void Road() {
    NewObject(ObjectKind::kGround);
    struct P {
      double u, dz;
    };
    const double cr = -kCurbRightM, cl = kCurbLeftM, h = kCurbHeightM, w = kSidewalkWidthM;
    // Right edge to left edge; the strip after point k has material strip_mat[k].
    const P prof[] = {{cr - w - 1.0, -0.05}, {cr - w, h}, {cr - 0.0, h}, {cr + 0.001, 0.0},
                      {-1.8, 0.0},           {-1.7, 0.0}, {1.69, 0.0}, {1.81, 0.0},
                      {cl - 0.001, 0.0},     {cl, h},     {cl + w, h}, {cl + w + 1.0, -0.05}};
    const int edge_mat = winter() ? kMatSnowCover : kMatGrass;
    const int strip_mat[] = {edge_mat,     kMatConcrete, kMatConcrete, kMatAsphalt,
                             kMatLanePaint, kMatAsphalt, -2 /*dashed*/, kMatAsphalt,
                             kMatConcrete, kMatConcrete, edge_mat};
    const int np = static_cast<int>(sizeof(prof) / sizeof(prof[0]));
    const auto& S = route_.samples();
    for (size_t i = 0; i + 1 < S.size(); ++i) {
      const RouteSample& a = S[i];
      const RouteSample& b = S[i + 1];
      const bool crossing = Crossing(a.s, b.s, kCornerMarginM);
      for (int k = 0; k + 1 < np; ++k) {
        int mat = strip_mat[k];
        if (mat == -2) mat = (std::fmod(a.s, 12.0) < 3.0) ? kMatLanePaint : kMatAsphalt;
        const bool verge = k <= 2 || k >= 8;  // outside the curbs
        if (crossing && verge) mat = kMatAsphalt;
        auto pt = [&](const RouteSample& r, const P& p) {
          const Eigen::Vector2d xy = r.p + p.u * r.n;
          return Eigen::Vector3d(xy.x(), xy.y(), r.ground_z + (crossing ? 0.0 : p.dz));
        };
        mesh_.AddQuad(mat, pt(a, prof[k]), pt(b, prof[k]), pt(b, prof[k + 1]),
                      pt(a, prof[k + 1]));
      }
    }
  }

  // ---- terrain: a height grid covering the corridor, just below the ribbon ----
  Status Terrain() {
    NewObject(ObjectKind::kGround);
    const double cell = 2.5, corridor = std::max(config_.corridor_m, config_.hinterland_m);
    Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
    for (const auto& s : route_.samples()) {
      lo = lo.cwiseMin(s.p);
      hi = hi.cwiseMax(s.p);
    }
    lo -= Eigen::Vector2d::Constant(corridor + 2 * cell);
    hi += Eigen::Vector2d::Constant(corridor + 2 * cell);
    const int64_t nx = static_cast<int64_t>(std::ceil((hi.x() - lo.x()) / cell)) + 1;
    const int64_t ny = static_cast<int64_t>(std::ceil((hi.y() - lo.y()) / cell)) + 1;
    if (nx * ny > 80'000'000) {
      return Error{"sim/world: route bounding box too large for the terrain grid (" +
                   std::to_string(nx) + " x " + std::to_string(ny) + " cells)"};
    }
    // Nearest route sample per grid vertex within the corridor (marked from the samples).
    std::vector<int32_t> nearest(static_cast<size_t>(nx * ny), -1);
    std::vector<float> dist(static_cast<size_t>(nx * ny), 1e30f);
    const int r = static_cast<int>(std::ceil(corridor / cell)) + 1;
    const auto& S = route_.samples();
    for (size_t i = 0; i < S.size(); ++i) {
      const int64_t cx = static_cast<int64_t>(std::lround((S[i].p.x() - lo.x()) / cell));
      const int64_t cy = static_cast<int64_t>(std::lround((S[i].p.y() - lo.y()) / cell));
      for (int64_t iy = std::max<int64_t>(0, cy - r); iy <= std::min(ny - 1, cy + r); ++iy) {
        for (int64_t ix = std::max<int64_t>(0, cx - r); ix <= std::min(nx - 1, cx + r); ++ix) {
          const double dx = lo.x() + ix * cell - S[i].p.x(), dy = lo.y() + iy * cell - S[i].p.y();
          const float d = static_cast<float>(std::sqrt(dx * dx + dy * dy));
          const size_t k = static_cast<size_t>(iy * nx + ix);
          if (d < dist[k]) {
            dist[k] = d;
            nearest[k] = static_cast<int32_t>(i);
          }
        }
      }
    }
    const int mat = winter() ? kMatSnowCover : kMatGrass;
    std::vector<uint32_t> vid(static_cast<size_t>(nx * ny), UINT32_MAX);
    auto vertex = [&](int64_t ix, int64_t iy) {
      const size_t k = static_cast<size_t>(iy * nx + ix);
      if (vid[k] == UINT32_MAX) {
        const double x = lo.x() + ix * cell, y = lo.y() + iy * cell;
        const double z = TerrainZ(S[static_cast<size_t>(nearest[k])].ground_z, dist[k], x, y);
        vid[k] = mesh_.AddVertex(mat, Eigen::Vector3d(x, y, z));
      }
      return vid[k];
    };
    const float limit = static_cast<float>(corridor);
    for (int64_t iy = 0; iy + 1 < ny; ++iy) {
      for (int64_t ix = 0; ix + 1 < nx; ++ix) {
        const size_t k00 = static_cast<size_t>(iy * nx + ix);
        const size_t k10 = k00 + 1, k01 = k00 + static_cast<size_t>(nx), k11 = k01 + 1;
        if (dist[k00] > limit || dist[k10] > limit || dist[k01] > limit || dist[k11] > limit) {
          continue;
        }
        const uint32_t a = vertex(ix, iy), b = vertex(ix + 1, iy);
        const uint32_t c = vertex(ix + 1, iy + 1), d = vertex(ix, iy + 1);
        mesh_.AddTriangle(mat, a, b, c);
        mesh_.AddTriangle(mat, a, c, d);
      }
    }
    return Ok{};
  }

  // The terrain's height at (x, y), dist_m from the route whose nearest sample's road lies at
  // road_z: flat just under the road ribbon, gentle undulation farther out.
  double TerrainZ(double road_z, double dist_m, double x, double y) const {
    const double ramp = std::clamp((dist_m - 14.0) / 20.0, 0.0, 1.0);
    return road_z - 0.08 + ramp * 0.6 * ValueNoise2(HashSeed({config_.seed, kStreamTerrain}), x, y, 35.0);
  }

  // ---- cross streets: their pavement from the road ribbon's edge out to the scene's edge,
  // on the terrain (TerrainZ from the nearest route sample, 4 cm up). An
  // arm ends where another stretch of the route is nearer than its own road: it has run
  // into that street's surroundings (a bend of the route ahead or behind). ----
  void CrossStreets() {
    if (cross_.empty()) return;
    NewObject(ObjectKind::kGround);
    const double far = std::max(config_.corridor_m, config_.hinterland_m);
    const double ribbon_edge[2] = {kCurbRightM + kSidewalkWidthM + 1.0, kCurbLeftM + kSidewalkWidthM + 1.0};
    const int mat = winter() ? kMatSnowCover : kMatAsphalt;
    const auto& S = route_.samples();
    for (double c : cross_) {
      for (int side : {-1, 1}) {
        // The pavement's corner at `along` metres from the centre line, u out; nullopt once
        // the arm has left its own road's surroundings.
        auto at = [&](double along, double u) -> std::optional<Eigen::Vector3d> {
          const Eigen::Vector3d p = route_.Point(c + along, side * u);
          const RouteFrame::Nearest n = route_.NearestSample(p.head<2>(), far + 10.0);
          if (n.index < 0 || n.distance_m < u - 2.0) return std::nullopt;
          const double z = TerrainZ(S[size_t(n.index)].ground_z, n.distance_m, p.x(), p.y()) + 0.04;
          return Eigen::Vector3d(p.x(), p.y(), z);
        };
        const double h = kCrossPavementHalfM;
        double u = ribbon_edge[side > 0 ? 1 : 0];
        // Strips 2.5 m deep, each sharing its near corners with the last one's far corners.
        auto a = at(-h, u), b = at(h, u);
        while (a && b && u < far) {
          u = std::min(far, u + 2.5);
          auto c_far = at(h, u), d_far = at(-h, u);
          if (!c_far || !d_far) break;
          mesh_.AddQuad(mat, *a, *b, *c_far, *d_far);
          a = d_far;
          b = c_far;
        }
      }
    }
  }

  // Box aligned with the route frame at arc length s: centre lateral offset u_center
  // (signed), length along the tangent, depth across, height from the ground.
  void FrameBox(int mat, const RouteSample& f, double along, double u_center, double length,
                double depth, double z0, double height) {
    const Eigen::Vector2d c = f.p + along * f.t + u_center * f.n;
    mesh_.AddBox(mat, Eigen::Vector3d(c.x(), c.y(), f.ground_z + z0), f.t, length, depth,
                 height);
  }

  // ---- building facades ----
  void Buildings(int side) {
    Rng rng(HashSeed({config_.seed, kStreamBuildings, side_key(side)}));
    const double curb = CurbM(side);
    double s = rng.Uniform(0, 15);
    uint64_t counter = 0;
    while (s < route_.length_m()) {
      const Zone z = ZoneAt(side, s);
      double len, setback, depth, height, gap;
      switch (z) {
        case Zone::kCommercial:
          len = rng.Uniform(14, 45), setback = curb + rng.Uniform(4.5, 10), depth = rng.Uniform(12, 22);
          height = rng.Uniform(6, 20), gap = rng.Bernoulli(0.5) ? rng.Uniform(3, 12) : rng.Uniform(0.5, 1.5);
          break;
        case Zone::kResidential:
          len = rng.Uniform(8, 16), setback = curb + rng.Uniform(8, 16), depth = rng.Uniform(8, 12);
          height = rng.Uniform(5, 9), gap = rng.Uniform(5, 14);
          break;
        case Zone::kOpen:
          len = rng.Uniform(20, 55), setback = curb + rng.Uniform(12, 35), depth = rng.Uniform(15, 35);
          height = rng.Uniform(5, 12), gap = rng.Uniform(15, 60);
          break;
        default:  // park: no buildings
          s += 20;
          rng.Uniform();
          continue;
      }
      const double recess = rng.Bernoulli(0.6) ? rng.Uniform(0.8, 2.5) : 0.0;
      const double p1 = rng.Uniform(0.2, 0.4), p2 = rng.Uniform(0.6, 0.8);
      const bool pilasters = z == Zone::kCommercial && rng.Bernoulli(0.5);
      const double pil_step = rng.Uniform(4, 6);
      const bool upper = rng.Bernoulli(0.3) && height > 8;
      const int mat = rng.Bernoulli(0.5) ? kMatBrick : (rng.Bernoulli(0.5) ? kMatPlaster : kMatConcrete);
      const uint64_t id = counter++;
      const double s_mid = s + len / 2;
      s += len + gap;
      if (s_mid > route_.length_m()) break;
      if (Removed(kStreamBuildings, side, id, 0.05)) continue;
      if (Crossing(s_mid - len / 2, s_mid + len / 2, 1.0)) continue;
      const RouteSample f = route_.At(s_mid);
      const double u_c = side * (setback + depth / 2);
      const Eigen::Vector2d c = f.p + u_c * f.n;
      if (!Clear(Footprint(c, f.t, len, depth + 1.0), setback - 1.0)) continue;
      NewObject(ObjectKind::kBuilding);
      const double sink = 0.5;
      // Three parts along the facade; the middle one recessed (an entrance, a courtyard).
      const double xa = -len / 2, xb = xa + p1 * len, xc = xa + p2 * len, xd = len / 2;
      FrameBox(mat, f, (xa + xb) / 2, u_c, xb - xa, depth, -sink, height + sink);
      FrameBox(mat, f, (xc + xd) / 2, u_c, xd - xc, depth, -sink, height + sink);
      FrameBox(mat, f, (xb + xc) / 2, side * (setback + recess + (depth - recess) / 2), xc - xb,
               depth - recess, -sink, height + sink);
      if (upper) {  // upper floors stepped back
        FrameBox(mat, f, 0, side * (setback + 2.5 + (depth - 2.5) / 2), len * 0.8, depth - 2.5,
                 height, rng.Uniform(3, 8));
      }
      if (pilasters) {
        for (double x = xa + 0.3; x < xd - 0.3; x += pil_step) {
          if (x > xb - 0.3 && x < xc + 0.3 && recess > 0) continue;
          FrameBox(mat, f, x, side * (setback - 0.175), 0.5, 0.35, -sink, height + sink);
        }
      }
    }
  }

  // Straight pieces (<= piece_m) following the route at lateral offset u, over [s0, s1].
  template <typename Fn>
  void Pieces(double s0, double s1, double u, double piece_m, Fn&& fn) {
    for (double a = s0; a < s1 - 0.5; a += piece_m) {
      const double b = std::min(s1, a + piece_m);
      const Eigen::Vector3d pa = route_.Point(a, u), pb = route_.Point(b, u);
      fn(pa, pb);
    }
  }

  // ---- property line: hedges and fences ----
  void Yard(int side) {
    Rng rng(HashSeed({config_.seed, kStreamYard, side_key(side)}));
    const double curb = CurbM(side);
    double s = rng.Uniform(0, 10);
    uint64_t counter = 0;
    while (s < route_.length_m()) {
      const Zone z = ZoneAt(side, s);
      const double len = rng.Uniform(8, 30);
      const double kind = rng.Uniform();
      const double a = curb + rng.Uniform(4.6, 6.2);
      const double height = rng.Uniform(1.0, 1.9);
      const double gap = rng.Uniform(3, 20);
      const uint64_t id = counter++;
      const double s0 = s, s1 = std::min(route_.length_m(), s + len);
      s += len + gap;
      double p_hedge = 0, p_chain = 0, p_wood = 0;
      switch (z) {
        case Zone::kResidential: p_hedge = 0.35, p_chain = 0.15, p_wood = 0.2; break;
        case Zone::kPark: p_hedge = 0.1, p_chain = 0.35; break;
        case Zone::kOpen: p_chain = 0.6; break;
        case Zone::kCommercial: p_hedge = 0.1, p_chain = 0.05; break;
      }
      if (Removed(kStreamYard, side, id, 0.1)) continue;
      if (Crossing(s0, s1, 0.5)) continue;
      const double u = side * a;
      if (!Clear({route_.Point(s0, u).head<2>(), route_.Point((s0 + s1) / 2, u).head<2>(),
                  route_.Point(s1, u).head<2>()},
                 a - 0.8)) {
        continue;
      }
      if (kind < p_hedge) {
        NewObject(ObjectKind::kHedge);
        Pieces(s0, s1, u, 3.0, [&](const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
          const Eigen::Vector2d d = (pb - pa).head<2>();
          const Eigen::Vector3d base = (pa + pb) / 2 + Eigen::Vector3d(0, 0, -0.1);
          mesh_.AddBox(kMatHedge, base, d.normalized(), d.norm() + 0.05, 0.9, height + 0.1);
        });
      } else if (kind < p_hedge + p_chain + p_wood) {
        const int mat = kind < p_hedge + p_chain ? kMatChainLink : kMatWoodFence;
        NewObject(ObjectKind::kFence);
        Pieces(s0, s1, u, 3.0, [&](const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
          const Eigen::Vector3d up(0, 0, height);
          mesh_.AddQuad(mat, pa, pb, pb + up, pa + up);
          mesh_.AddPrism(kMatMetalPole, pa - Eigen::Vector3d(0, 0, 0.1), 0.04, height + 0.15, 6);
        });
      }
    }
  }

  void Tree(Rng& rng, const Eigen::Vector3d& base, uint64_t shape_seed, double scale) {
    const double trunk_r = rng.Uniform(0.12, 0.35) * scale;
    const double trunk_h = rng.Uniform(2.0, 3.8) * scale;
    const double crown_r = rng.Uniform(1.6, 3.8) * scale;
    const double crown_h = crown_r * rng.Uniform(1.0, 1.6);
    const int n_branch = rng.UniformInt(4, 6);
    const int n_blob = rng.UniformInt(5, 8);
    NewObject(ObjectKind::kTreeTrunk);
    const Eigen::Vector3d top = base + Eigen::Vector3d(0, 0, trunk_h);
    mesh_.AddPrism(kMatBark, base - Eigen::Vector3d(0, 0, 0.2), trunk_r, trunk_h + 0.2 + crown_h * 0.4, 7);
    Rng shape(shape_seed);
    for (int i = 0; i < n_branch; ++i) {
      const double ang = 2 * M_PI * (i + shape.Uniform(0, 0.6)) / n_branch;
      const double reach = crown_r * shape.Uniform(0.6, 0.95);
      const Eigen::Vector3d tip = top + Eigen::Vector3d(reach * std::cos(ang), reach * std::sin(ang),
                                                        crown_h * shape.Uniform(0.4, 0.85));
      mesh_.AddStrut(kMatBark, top + Eigen::Vector3d(0, 0, shape.Uniform(0, 0.6)), tip,
                     trunk_r * 0.35, 5);
    }
    if (winter()) return;  // bare in winter: trunk and branches only
    NewObject(ObjectKind::kTreeCrown);
    const Eigen::Vector3d cc = top + Eigen::Vector3d(0, 0, crown_h * 0.5);
    for (int i = 0; i < n_blob; ++i) {
      const Eigen::Vector3d off(shape.Uniform(-0.45, 0.45) * crown_r,
                                shape.Uniform(-0.45, 0.45) * crown_r,
                                shape.Uniform(-0.3, 0.3) * crown_h);
      const double br = crown_r * shape.Uniform(0.45, 0.7);
      mesh_.AddBlob(kMatFoliage, cc + off,
                    Eigen::Vector3d(br, br, br * crown_h / crown_r * shape.Uniform(0.8, 1.1)),
                    0.25, shape.Next());
    }
  }

  // ---- street trees in the verge at the back of the sidewalk ----
  void StreetTrees(int side) {
    Rng rng(HashSeed({config_.seed, kStreamTrees, side_key(side)}));
    const double curb = CurbM(side);
    double s = rng.Uniform(0, 8);
    uint64_t counter = 0;
    while (s < route_.length_m()) {
      const Zone z = ZoneAt(side, s);
      const double p = z == Zone::kResidential ? 0.75 : z == Zone::kPark ? 0.85
                       : z == Zone::kCommercial ? 0.35 : 0.2;
      const bool present = rng.Bernoulli(p);
      const double a = curb + rng.Uniform(2.4, 3.2);
      const uint64_t shape_seed = rng.Next();
      const uint64_t id = counter++;
      const double s_here = s;
      s += rng.Uniform(8, 15);
      Rng tree_rng(shape_seed ^ 0x5bd1e995u);
      if (!present || Removed(kStreamTrees, side, id, 0.03)) continue;
      if (Crossing(s_here, s_here, 1.5)) continue;
      const Eigen::Vector3d base = route_.Point(s_here, side * a);
      if (!Clear({base.head<2>()}, a - 0.5)) continue;
      Tree(tree_rng, base, shape_seed, 1.0);
    }
  }

  // ---- scattered trees in parks ----
  void ParkTrees(int side) {
    Rng rng(HashSeed({config_.seed, kStreamPark, side_key(side)}));
    const double curb = CurbM(side);
    uint64_t counter = 0;
    for (double s = 0; s < route_.length_m(); s += 10) {
      const int n = rng.UniformInt(0, 2);
      for (int i = 0; i < n; ++i) {
        const double ds = rng.Uniform(0, 10);
        const double a = curb + rng.Uniform(7, 40);
        const double scale = rng.Uniform(0.8, 1.4);
        const uint64_t shape_seed = rng.Next();
        const uint64_t id = counter++;
        if (ZoneAt(side, s + ds) != Zone::kPark) continue;
        if (Removed(kStreamPark, side, id, 0.03)) continue;
        if (Crossing(s + ds, s + ds, 3.0)) continue;
        const Eigen::Vector3d base = route_.Point(s + ds, side * a);
        if (!Clear({base.head<2>()}, curb + 4.0)) continue;
        Rng tree_rng(shape_seed ^ 0x5bd1e995u);
        Tree(tree_rng, base, shape_seed, scale);
      }
    }
  }

  // ---- sidewalk furniture: light poles and signs ----
  void Sidewalk(int side) {
    Rng rng(HashSeed({config_.seed, kStreamSidewalk, side_key(side)}));
    const double curb = CurbM(side);
    const bool poles_here = side < 0 || rng.Bernoulli(0.5);
    uint64_t counter = 0;
    if (poles_here) {
      for (double s = rng.Uniform(0, 20); s < route_.length_m(); s += rng.Uniform(28, 45)) {
        const double a = curb + 0.6;
        const double h = rng.Uniform(7, 9.5);
        const uint64_t id = counter++;
        if (Removed(kStreamSidewalk, side, id, 0.02)) continue;
        if (Crossing(s, s, kCornerMarginM + 0.5)) continue;
        const RouteSample f = route_.At(s);
        const Eigen::Vector2d xy = f.p + side * a * f.n;
        if (!Clear({xy}, a - 0.3)) continue;
        NewObject(ObjectKind::kPole);
        const Eigen::Vector3d base(xy.x(), xy.y(), f.ground_z);
        mesh_.AddPrism(kMatMetalPole, base - Eigen::Vector3d(0, 0, 0.1), 0.11, h + 0.1, 8);
        const Eigen::Vector2d arm = -side * 1.8 * f.n;
        const Eigen::Vector3d top = base + Eigen::Vector3d(0, 0, h - 0.2);
        const Eigen::Vector3d tip = top + Eigen::Vector3d(arm.x(), arm.y(), 0.2);
        mesh_.AddStrut(kMatMetalPole, top, tip, 0.05, 6);
        mesh_.AddBox(kMatMetalPole, tip - Eigen::Vector3d(0, 0, 0.2), f.n, 0.6, 0.3, 0.2);
      }
    }
    for (double s = rng.Uniform(0, 40); s < route_.length_m(); s += rng.Uniform(35, 110)) {
      const double a = curb + 0.4;
      const double post_h = rng.Uniform(2.1, 2.8);
      const double plate = rng.Uniform(0.55, 0.9);
      const uint64_t id = counter++;
      if (Removed(kStreamSidewalk, side, id, 0.1)) continue;
      if (Crossing(s + 1.5, s + 1.5, kCornerMarginM + 0.5)) continue;
      const RouteSample f = route_.At(s);
      const Eigen::Vector2d xy = f.p + side * a * f.n + 1.5 * f.t;
      if (!Clear({xy}, a - 0.3)) continue;
      NewObject(ObjectKind::kSign);
      const Eigen::Vector3d base(xy.x(), xy.y(), f.ground_z);
      mesh_.AddPrism(kMatMetalPole, base - Eigen::Vector3d(0, 0, 0.1), 0.04, post_h + plate, 6);
      // Plate faces traffic on this side of the road (normal along the tangent).
      const Eigen::Vector2d off = 0.06 * (side < 0 ? -f.t : f.t);
      mesh_.AddBox(kMatSignFace, base + Eigen::Vector3d(off.x(), off.y(), post_h), f.n, plate, 0.03,
                   plate);
    }
  }

  // ---- parked cars in the parking lanes (redrawn for every change seed) ----
  void ParkedCars(int side) {
    Rng rng(config_.parked_car_seed != 0
                ? HashSeed({config_.seed, config_.parked_car_seed, kStreamCars, side_key(side), 0x5041524bu})
                : HashSeed({config_.seed, config_.change_seed, kStreamCars, side_key(side)}));
    const double curb = CurbM(side);
    double s = rng.Uniform(0, 6);
    while (s < route_.length_m()) {
      const double slot = rng.Uniform(6.0, 7.5);
      const Zone z = ZoneAt(side, s);
      const double p = z == Zone::kCommercial ? 0.55 : z == Zone::kResidential ? 0.45
                       : z == Zone::kPark ? 0.15 : 0.08;
      const bool occupied = rng.Bernoulli(p);
      const double len = rng.Uniform(4.1, 4.9), width = rng.Uniform(1.72, 1.9);
      const double body_h = rng.Uniform(0.65, 0.85), cabin_h = rng.Uniform(0.5, 0.65);
      const double shift = rng.Uniform(-0.4, 0.4);
      const double col = rng.Uniform();
      const int mat = col < 0.35 ? kMatCarDark : col < 0.7 ? kMatCarMid : kMatCarLight;
      const double s_mid = s + slot / 2 + shift;
      s += slot;
      if (!occupied || s_mid > route_.length_m()) continue;
      // No parking within 9 m of an intersection (Toronto's parking rules).
      if (Crossing(s_mid - len / 2, s_mid + len / 2, kCrossPavementHalfM + 9.0 - kCrossAllowanceHalfM)) continue;
      const double a = curb - 0.25 - width / 2;
      const RouteSample f = route_.At(s_mid);
      const Eigen::Vector2d c = f.p + side * a * f.n;
      if (!Clear(Footprint(c, f.t, len, width), a - width / 2 - 0.2)) continue;
      NewObject(ObjectKind::kParkedCar);
      FrameBox(mat, f, shift * 0 + 0, side * a, len, width, 0.28, body_h);
      FrameBox(mat, f, -0.1 * len, side * a, 0.55 * len, width - 0.15, 0.28 + body_h, cabin_h);
      for (double i : {-0.32, 0.32}) {
        for (double j : {-0.5, 0.5}) {
          FrameBox(mat == kMatCarLight ? kMatCarDark : mat, f, i * len,
                   side * a + j * (width - 0.25), 0.6, 0.22, 0.0, 0.6);
        }
      }
    }
  }

  // ---- changes between drives: a few new structures (containers, walls) ----
  void AddedStructures(int side) {
    Rng rng(HashSeed({config_.seed, config_.change_seed, kStreamAdded, side_key(side)}));
    const double curb = CurbM(side);
    for (double s = rng.Uniform(0, 100); s < route_.length_m(); s += rng.Uniform(120, 260)) {
      const bool container = rng.Bernoulli(0.5);
      const double a = curb + rng.Uniform(4.5, 6.0);
      const RouteSample f = route_.At(s);
      if (container) {
        const double w = 2.44, l = rng.Bernoulli(0.5) ? 6.06 : 12.19;
        const Eigen::Vector2d c = f.p + side * (a + w / 2) * f.n;
        if (Crossing(s - l / 2, s + l / 2, 1.0) || !Clear(Footprint(c, f.t, l, w), a - 0.5)) continue;
        NewObject(ObjectKind::kStructure);
        FrameBox(kMatContainer, f, 0, side * (a + w / 2), l, w, -0.1, 2.7);
      } else {
        const double l = rng.Uniform(8, 16), h = rng.Uniform(1.5, 2.5);
        const Eigen::Vector2d c = f.p + side * (a + 0.15) * f.n;
        if (Crossing(s - l / 2, s + l / 2, 1.0) || !Clear(Footprint(c, f.t, l, 0.3), a - 0.5)) continue;
        NewObject(ObjectKind::kStructure);
        FrameBox(kMatConcrete, f, 0, side * (a + 0.15), l, 0.3, -0.2, h + 0.2);
      }
    }
  }

  // ---- beyond the first row: the city out to hinterland_m ----
  // The route's surroundings continue as the Ontario survey grid lays a city out: parallel
  // streets in a 66 ft (20.1 m) road allowance with blocks of two back-to-back rows of lots
  // 30-40 m (100-130 ft) deep between them, so a street every 80-100 m. Each lot row holds
  // buildings set back from their own street, with backyard trees along the lot lines;
  // parks and open land hold tree lines and a few large low buildings. What a radar sees
  // from 40 m to its 200 m range on a real street is this: facades and tree lines of the
  // blocks behind the first row.
  void Hinterland(int side) {
    if (config_.hinterland_m <= 0) return;
    constexpr double kRoadAllowanceM = 20.1;
    const double curb = CurbM(side);
    uint64_t counter = 0;
    const double length = route_.length_m();
    for (double s0 = 0; s0 < length; s0 += 220.0) {  // one block of lot depths per 220 m
      Rng block(HashSeed({config_.seed, kStreamHinterland, side_key(side),
                          static_cast<uint64_t>(s0 / 220.0)}));
      const double lot = block.Uniform(30, 40);
      // Lot lines (back of lot) and street edges, counting outward from the first row.
      for (int j = 1;; ++j) {
        const double street = curb + 2 * j * lot + (j - 1) * kRoadAllowanceM;
        if (street - lot > config_.hinterland_m) break;
        // Zone of this street's two facing rows.
        const double zu = block.Uniform();
        const Zone z = zu < 0.25 ? Zone::kCommercial : zu < 0.75 ? Zone::kResidential
                       : zu < 0.88 ? Zone::kPark : Zone::kOpen;
        for (int facing : {-1, 1}) {  // -1: the row backing onto the nearer block
          const double front = facing < 0 ? street : street + kRoadAllowanceM;
          BuildingRow(side, z, s0, std::min(length, s0 + 220.0), front, facing, &block, &counter);
          // Backyard trees along the back lot line of this row.
          const double back = front + facing * lot;
          TreeLine(side, z, s0, std::min(length, s0 + 220.0), back, &block, &counter);
        }
        TreeLine(side, z, s0, std::min(length, s0 + 220.0), street + kRoadAllowanceM / 2 - 6.5,
                 &block, &counter);  // street trees of the parallel street
      }
    }
  }

  // A row of buildings with fronts at lateral offset `front` (from the route, this side)
  // facing `facing` (+1 away from the route: the building lies beyond its front).
  void BuildingRow(int side, Zone z, double s0, double s1, double front, int facing, Rng* rng,
                   uint64_t* counter) {
    if (z == Zone::kPark) return;
    double s = s0 + rng->Uniform(0, 10);
    while (s < s1) {
      double len, setback, depth, height, gap;
      if (z == Zone::kCommercial) {
        len = rng->Uniform(15, 50), setback = rng->Uniform(0, 6), depth = rng->Uniform(15, 30);
        height = rng->Uniform(8, 30), gap = rng->Uniform(0.5, 8);
      } else if (z == Zone::kResidential) {
        len = rng->Uniform(8, 15), setback = rng->Uniform(6, 10), depth = rng->Uniform(9, 14);
        height = rng->Uniform(5, 9), gap = rng->Uniform(3, 9);
      } else {  // open land: warehouses, schools, depots
        len = rng->Uniform(25, 70), setback = rng->Uniform(10, 30), depth = rng->Uniform(20, 40);
        height = rng->Uniform(5, 12), gap = rng->Uniform(30, 90);
      }
      const int mat = rng->Bernoulli(0.5) ? kMatBrick : (rng->Bernoulli(0.5) ? kMatPlaster : kMatConcrete);
      const uint64_t id = (*counter)++;
      const double s_mid = s + len / 2;
      s += len + gap;
      if (s_mid > s1) break;
      if (Removed(kStreamHinterland, side, id, 0.05)) continue;
      if (Crossing(s_mid - len / 2, s_mid + len / 2, 1.0)) continue;
      const RouteSample f = route_.At(s_mid);
      const double u_near = front + facing * setback;
      const double u_c = side * (u_near + facing * depth / 2);
      const Eigen::Vector2d c = f.p + u_c * f.n;
      // On the inside of a bend a far row folds back over the road: keep it off the corridor.
      const double u_min = facing < 0 ? u_near - depth : u_near;
      if (!Clear(Footprint(c, f.t, len, depth), std::min(u_min, config_.corridor_m) - 2.0)) continue;
      NewObject(ObjectKind::kBuilding);
      FrameBox(mat, f, 0, u_c, len, depth, -0.5, height + 0.5);
    }
  }

  // Trees every 6-14 m along lateral offset u (denser in parks and residential yards).
  void TreeLine(int side, Zone z, double s0, double s1, double u, Rng* rng, uint64_t* counter) {
    const double p = z == Zone::kPark ? 0.9 : z == Zone::kResidential ? 0.6
                     : z == Zone::kCommercial ? 0.2 : 0.4;
    for (double s = s0 + rng->Uniform(0, 6); s < s1; s += rng->Uniform(6, 14)) {
      const bool present = rng->Bernoulli(p);
      const double jitter = rng->Uniform(-2, 2);
      const double scale = rng->Uniform(0.9, 1.5);
      const uint64_t shape_seed = rng->Next();
      const uint64_t id = (*counter)++;
      if (!present || Removed(kStreamHinterland, side, id, 0.03)) continue;
      if (Crossing(s, s, 2.0)) continue;
      const Eigen::Vector3d base = route_.Point(s, side * (u + jitter));
      if (!Clear({base.head<2>()}, std::min(u, config_.corridor_m) - 3.0)) continue;
      Rng tree_rng(shape_seed ^ 0x5bd1e995u);
      Tree(tree_rng, base, shape_seed, scale);
    }
  }

  // ---- winter: snowbanks ploughed onto the curb edge ----
  void Snowbanks(int side) {
    const uint64_t nseed = HashSeed({config_.seed, config_.change_seed, kStreamSnow, side_key(side)});
    const double curb = CurbM(side);
    const auto& S = route_.samples();
    bool open = false;
    for (size_t i = 0; i + 1 < S.size(); ++i) {
      const double s = S[i].s;
      // Gaps (driveways, crossings) where the low-frequency noise is negative enough.
      const double g = ValueNoise2(nseed, s, 0, 9.0);
      if (g < -0.45 || Crossing(s, S[i + 1].s, kCornerMarginM)) {
        open = false;
        continue;
      }
      if (!open) {
        NewObject(ObjectKind::kSnowbank);
        open = true;
      }
      auto section = [&](const RouteSample& r, double k) {
        const double h = 0.45 + 0.35 * (1 + ValueNoise2(nseed + 1, r.s, 0, 6.0)) * k;
        const double w = 1.4;
        const double u0 = curb - 0.2;  // spills slightly onto the parking lane edge
        const double us[5] = {u0, u0 + 0.35, u0 + w / 2, u0 + w - 0.3, u0 + w};
        const double hs[5] = {0.0, 0.7 * h, h, 0.75 * h, 0.0};
        std::array<Eigen::Vector3d, 5> out;
        for (int j = 0; j < 5; ++j) {
          const Eigen::Vector2d xy = r.p + side * us[j] * r.n;
          out[static_cast<size_t>(j)] = Eigen::Vector3d(xy.x(), xy.y(), r.ground_z + hs[j] + (j ? kCurbHeightM * 0.5 : -0.02));
        }
        return out;
      };
      const auto a = section(S[i], 1.0), b = section(S[i + 1], 1.0);
      for (size_t j = 0; j + 1 < 5; ++j) mesh_.AddQuad(kMatSnowbank, a[j], b[j], b[j + 1], a[j + 1]);
    }
  }

  const RouteFrame& route_;
  const WorldConfig& config_;
  const std::vector<double>& cross_;
  MeshBuilder& mesh_;
  std::vector<WorldObject>& objects_;
};

}  // namespace

Status BuildLayout(const RouteFrame& route, const WorldConfig& config, const std::vector<double>& cross_s_m,
                   MeshBuilder& mesh, std::vector<WorldObject>& objects) {
  return LayoutBuilder(route, config, cross_s_m, mesh, objects).Run();
}

}  // namespace whiteout::sim::internal
