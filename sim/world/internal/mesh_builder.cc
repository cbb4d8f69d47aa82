#include "sim/world/internal/mesh_builder.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>

#include "sim/world/random.h"

namespace whiteout::sim::internal {

uint32_t MeshBuilder::AddVertex(int material, const Eigen::Vector3d& p) {
  auto& m = meshes_[static_cast<size_t>(material)];
  const uint32_t id = static_cast<uint32_t>(m.vertices.size() / 3);
  m.vertices.push_back(static_cast<float>(p.x()));
  m.vertices.push_back(static_cast<float>(p.y()));
  m.vertices.push_back(static_cast<float>(p.z()));
  return id;
}

void MeshBuilder::AddTriangle(int material, uint32_t a, uint32_t b, uint32_t c) {
  auto& m = meshes_[static_cast<size_t>(material)];
  m.indices.push_back(a);
  m.indices.push_back(b);
  m.indices.push_back(c);
  m.object_of_triangle.push_back(object_);
}

void MeshBuilder::AddQuad(int material, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const uint32_t ia = AddVertex(material, a), ib = AddVertex(material, b);
  const uint32_t ic = AddVertex(material, c), id = AddVertex(material, d);
  AddTriangle(material, ia, ib, ic);
  AddTriangle(material, ia, ic, id);
}

void MeshBuilder::AddBox(int material, const Eigen::Vector3d& base,
                         const Eigen::Vector2d& forward, double length, double width,
                         double height) {
  const Eigen::Vector3d f(forward.x() * length / 2, forward.y() * length / 2, 0);
  const Eigen::Vector3d l(-forward.y() * width / 2, forward.x() * width / 2, 0);
  const Eigen::Vector3d up(0, 0, height);
  // Corner (i, j, z) with i along forward, j along left, index z*4 + (i>0) + 2*(j>0).
  std::array<uint32_t, 8> v;
  for (int k = 0; k < 8; ++k) {
    const double i = (k & 1) ? 1 : -1, j = (k & 2) ? 1 : -1;
    v[static_cast<size_t>(k)] =
        AddVertex(material, base + i * f + j * l + ((k & 4) ? up : Eigen::Vector3d::Zero()));
  }
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& q : faces) {
    AddTriangle(material, v[static_cast<size_t>(q[0])], v[static_cast<size_t>(q[1])],
                v[static_cast<size_t>(q[2])]);
    AddTriangle(material, v[static_cast<size_t>(q[0])], v[static_cast<size_t>(q[2])],
                v[static_cast<size_t>(q[3])]);
  }
}

void MeshBuilder::AddPrism(int material, const Eigen::Vector3d& base, double radius,
                           double height, int sides) {
  AddStrut(material, base, base + Eigen::Vector3d(0, 0, height), radius, sides);
}

void MeshBuilder::AddStrut(int material, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           double radius, int sides) {
  const Eigen::Vector3d axis = (b - a).normalized();
  Eigen::Vector3d e1 = axis.unitOrthogonal();
  const Eigen::Vector3d e2 = axis.cross(e1);
  std::vector<uint32_t> lo(static_cast<size_t>(sides)), hi(static_cast<size_t>(sides));
  for (int i = 0; i < sides; ++i) {
    const double ang = 2 * M_PI * i / sides;
    const Eigen::Vector3d off = radius * (std::cos(ang) * e1 + std::sin(ang) * e2);
    lo[static_cast<size_t>(i)] = AddVertex(material, a + off);
    hi[static_cast<size_t>(i)] = AddVertex(material, b + off);
  }
  const uint32_t cb = AddVertex(material, a), ct = AddVertex(material, b);
  for (int i = 0; i < sides; ++i) {
    const size_t j = static_cast<size_t>(i), k = static_cast<size_t>((i + 1) % sides);
    AddTriangle(material, lo[j], lo[k], hi[k]);
    AddTriangle(material, lo[j], hi[k], hi[j]);
    AddTriangle(material, cb, lo[k], lo[j]);
    AddTriangle(material, ct, hi[j], hi[k]);
  }
}

namespace {

struct Icosphere {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> f;
};

const Icosphere& UnitIcosphere() {
  static const Icosphere ico = [] {
    Icosphere s;
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    const double raw[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (const auto& r : raw) s.v.push_back(Eigen::Vector3d(r[0], r[1], r[2]).normalized());
    const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                              {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                              {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                              {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.v.push_back((s.v[static_cast<size_t>(a)] + s.v[static_cast<size_t>(b)]).normalized());
      const int id = static_cast<int>(s.v.size()) - 1;
      mid[key] = id;
      return id;
    };
    for (const auto& fc : faces) {
      const int a = midpoint(fc[0], fc[1]), b = midpoint(fc[1], fc[2]), c = midpoint(fc[2], fc[0]);
      s.f.push_back({fc[0], a, c});
      s.f.push_back({fc[1], b, a});
      s.f.push_back({fc[2], c, b});
      s.f.push_back({a, b, c});
    }
    return s;
  }();
  return ico;
}

}  // namespace

void MeshBuilder::AddBlob(int material, const Eigen::Vector3d& center,
                          const Eigen::Vector3d& radii, double jitter, uint64_t seed) {
  const Icosphere& ico = UnitIcosphere();
  Rng rng(seed);
  std::vector<uint32_t> ids(ico.v.size());
  for (size_t i = 0; i < ico.v.size(); ++i) {
    const double r = 1.0 + jitter * (2 * rng.Uniform() - 1);
    ids[i] = AddVertex(material, center + r * ico.v[i].cwiseProduct(radii));
  }
  for (const auto& f : ico.f) {
    AddTriangle(material, ids[static_cast<size_t>(f[0])], ids[static_cast<size_t>(f[1])],
                ids[static_cast<size_t>(f[2])]);
  }
}

}  // namespace whiteout::sim::internal
