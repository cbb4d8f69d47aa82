#include "sim/world/world.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>

namespace whiteout::sim {

struct World::Impl {
  WorldConfig config;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Material> materials;
  std::vector<std::string> material_names;
  std::vector<WorldObject> objects;
  std::vector<int> geometry_material;                 // Embree geomID -> material
  std::vector<std::vector<uint32_t>> primitive_object;  // geomID, primID -> object
  size_t num_triangles = 0;
  double ground_z = 0;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::~World() = default;

Result<std::unique_ptr<World>> World::Build(const WorldConfig& config) {
  if (config.centerline_enu.size() < 2) {
    return Error{"sim/world: the route centerline needs at least 2 points"};
  }
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->device = rtcNewDevice(nullptr);
  if (!impl->device) return Error{"sim/world: rtcNewDevice failed"};
  impl->scene = rtcNewScene(impl->device);
  impl->materials.push_back({0.12f, 0.05f, 0.f, 0.f});
  impl->material_names.push_back("asphalt");
  // Skeleton: one large ground quad at the first centerline point's road height.
  Eigen::Vector3d p0 = config.centerline_enu.front() - config.origin_enu;
  impl->ground_z = p0.z() - config.sensor_height_m;
  RTCGeometry g = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  float* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 12, 4));
  const float h = 1e4f, z = static_cast<float>(impl->ground_z);
  const float vs[12] = {-h, -h, z, h, -h, z, h, h, z, -h, h, z};
  for (int i = 0; i < 12; ++i) v[i] = vs[i];
  unsigned* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, 2));
  const unsigned is[6] = {0, 1, 2, 0, 2, 3};
  for (int i = 0; i < 6; ++i) idx[i] = is[i];
  rtcCommitGeometry(g);
  rtcAttachGeometry(impl->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(impl->scene);
  impl->geometry_material.push_back(0);
  impl->primitive_object.push_back({0, 0});
  impl->objects.push_back({ObjectKind::kGround, Eigen::Vector3f(0, 0, z),
                           Eigen::Vector3f(h, h, 0)});
  impl->num_triangles = 2;
  return std::unique_ptr<World>(new World(std::move(impl)));
}

const Eigen::Vector3d& World::origin_enu() const { return impl_->config.origin_enu; }
const Material& World::material(int material_id) const {
  return impl_->materials.at(static_cast<size_t>(material_id));
}
int World::num_materials() const { return static_cast<int>(impl_->materials.size()); }
const std::string& World::material_name(int material_id) const {
  return impl_->material_names.at(static_cast<size_t>(material_id));
}
const std::vector<WorldObject>& World::objects() const { return impl_->objects; }
size_t World::num_triangles() const { return impl_->num_triangles; }

std::optional<SurfaceHit> World::FirstHit(const Eigen::Vector3f& origin_local,
                                          const Eigen::Vector3f& dir_unit, float near_m,
                                          float far_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = origin_local.x();
  rh.ray.org_y = origin_local.y();
  rh.ray.org_z = origin_local.z();
  rh.ray.dir_x = dir_unit.x();
  rh.ray.dir_y = dir_unit.y();
  rh.ray.dir_z = dir_unit.z();
  rh.ray.tnear = near_m;
  rh.ray.tfar = far_m;
  rh.ray.time = 0;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const float len = n.norm();
  SurfaceHit hit;
  hit.range_m = rh.ray.tfar;
  hit.cos_incidence = len > 0 ? std::abs(n.dot(dir_unit)) / len : 1.0;
  hit.material_id = impl_->geometry_material[rh.hit.geomID];
  hit.geometry_id = impl_->primitive_object[rh.hit.geomID][rh.hit.primID];
  return hit;
}

int World::AllHits(const Eigen::Vector3f& origin_local, const Eigen::Vector3f& dir_unit,
                   float far_m, std::span<SurfaceHit> out) const {
  int n = 0;
  float near_m = 0.f;
  while (n < static_cast<int>(out.size())) {
    auto hit = FirstHit(origin_local, dir_unit, near_m, far_m);
    if (!hit) break;
    out[static_cast<size_t>(n++)] = *hit;
    near_m = static_cast<float>(hit->range_m) + 1e-3f;
  }
  return n;
}

double World::GroundZ(double, double) const { return impl_->ground_z; }

}  // namespace whiteout::sim
