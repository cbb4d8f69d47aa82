#include "sim/world/sweep_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/world/internal/embree_ray.h"
#include "sim/world/internal/mesh_builder.h"
#include "sim/world/materials.h"
#include "sim/world/traffic_geometry.h"

namespace whiteout::sim {

Result<std::shared_ptr<const Traffic::Geometry>> BuildTrafficGeometry(
    const std::vector<AgentPrototype>& prototypes) {
  auto g = std::make_shared<Traffic::Geometry>();
  g->device = rtcNewDevice("threads=1");
  if (!g->device) return Error{"sim/traffic: rtcNewDevice failed"};
  for (const AgentPrototype& p : prototypes) {
    internal::MeshBuilder mesh(kNumMaterials);
    for (const auto& part : p.parts) {
      mesh.AddBox(part.material_id, part.base_center, Eigen::Vector2d(1, 0), part.size_m.x(),
                  part.size_m.y(), part.size_m.z());
    }
    RTCScene scene = rtcNewScene(g->device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    std::vector<int> materials;
    for (int mat = 0; mat < kNumMaterials; ++mat) {
      const auto& m = mesh.meshes()[size_t(mat)];
      if (m.indices.empty()) continue;
      RTCGeometry geom = rtcNewGeometry(g->device, RTC_GEOMETRY_TYPE_TRIANGLE);
      float* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                             3 * sizeof(float), m.vertices.size() / 3));
      unsigned* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.indices.size() / 3));
      if (!v || !idx) {
        rtcReleaseGeometry(geom);
        rtcReleaseScene(scene);
        return Error{"sim/traffic: Embree could not allocate geometry buffers"};
      }
      std::copy(m.vertices.begin(), m.vertices.end(), v);
      std::copy(m.indices.begin(), m.indices.end(), idx);
      rtcCommitGeometry(geom);
      const unsigned id = rtcAttachGeometry(scene, geom);
      rtcReleaseGeometry(geom);
      if (materials.size() <= id) materials.resize(id + 1, 0);
      materials[id] = mat;
    }
    rtcCommitScene(scene);
    g->prototypes.push_back(scene);
    g->geometry_material.push_back(std::move(materials));
  }
  if (rtcGetDeviceError(g->device) != RTC_ERROR_NONE) return Error{"sim/traffic: Embree failed to build the prototypes"};
  return std::shared_ptr<const Traffic::Geometry>(std::move(g));
}

struct SweepScene::Impl {
  const Traffic* traffic = nullptr;
  RTCScene scene = nullptr;
  double t0 = 0, t1 = 0;
  struct Moving {
    int agent;
    int prototype;
    double yaw[kTimeSteps];
    Eigen::Vector3d velocity[kTimeSteps];
  };
  std::vector<Moving> moving;  // by instance geomID

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
  float RayTime(double t_s) const {
    return t1 > t0 ? float(std::clamp((t_s - t0) / (t1 - t0), 0.0, 1.0)) : 0.f;
  }
  // The hit of instance `inst` at ray time tau: normal from object space to local, velocity.
  void Fill(unsigned inst, unsigned geom, const Eigen::Vector3f& ng_object, const Eigen::Vector3f& dir,
            float tau, float range, SurfaceHit& hit) const {
    const Moving& m = moving[inst];
    const double x = double(tau) * (kTimeSteps - 1);
    const int j = std::min(kTimeSteps - 2, int(x));
    const double f = x - j;
    double dyaw = m.yaw[j + 1] - m.yaw[j];
    dyaw = std::remainder(dyaw, 2 * M_PI);
    const double yaw = m.yaw[j] + f * dyaw;
    const float c = float(std::cos(yaw)), s = float(std::sin(yaw));
    const Eigen::Vector3f n(c * ng_object.x() - s * ng_object.y(), s * ng_object.x() + c * ng_object.y(),
                            ng_object.z());
    const float len = n.norm();
    hit.range_m = range;
    hit.cos_incidence = len > 0 ? std::abs(n.dot(dir)) / len : 1.0;
    hit.material_id = traffic->geometry().geometry_material[size_t(m.prototype)][geom];
    hit.geometry_id = kMovingObject;
    hit.agent = m.agent;
    if (len > 0) hit.normal_local = (n.dot(dir) > 0 ? -n : n) / len;
    hit.velocity_local = ((1 - f) * m.velocity[j] + f * m.velocity[j + 1]).cast<float>();
  }
};

SweepScene::SweepScene(const World& world, const Traffic* traffic, double t0_s, double t1_s,
                       const Eigen::Vector3d& center_local, double radius_m)
    : world_(world), impl_(std::make_unique<Impl>()) {
  if (!traffic) return;
  Impl& I = *impl_;
  I.traffic = traffic;
  I.t0 = t0_s;
  I.t1 = std::max(t1_s, t0_s);
  const auto& geometry = traffic->geometry();
  const auto& agents = traffic->agents();
  for (size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    if (!traffic->OnRoad(a, I.t0) && !traffic->OnRoad(a, I.t1)) continue;
    const AgentState s0 = traffic->StateAt(a, I.t0);
    if ((s0.position_local - center_local).head<2>().norm() > radius_m + 10.0) continue;
    if (!I.scene) {
      I.scene = rtcNewScene(geometry.device);
      rtcSetSceneFlags(I.scene, RTC_SCENE_FLAG_NONE);
    }
    Impl::Moving m;
    m.agent = int(i);
    m.prototype = a.prototype;
    RTCGeometry inst = rtcNewGeometry(geometry.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, geometry.prototypes[size_t(a.prototype)]);
    rtcSetGeometryTimeStepCount(inst, kTimeSteps);
    for (int j = 0; j < kTimeSteps; ++j) {
      const double t = I.t0 + (I.t1 - I.t0) * j / (kTimeSteps - 1);
      const AgentState st = traffic->StateAt(a, t);
      const double yaw = std::atan2(st.R_local_agent(1, 0), st.R_local_agent(0, 0));
      m.yaw[j] = yaw;
      m.velocity[j] = st.velocity_local;
      RTCQuaternionDecomposition qd;
      rtcInitQuaternionDecomposition(&qd);
      qd.quaternion_r = float(std::cos(yaw / 2));
      qd.quaternion_k = float(std::sin(yaw / 2));
      qd.translation_x = float(st.position_local.x());
      qd.translation_y = float(st.position_local.y());
      qd.translation_z = float(st.position_local.z());
      rtcSetGeometryTransformQuaternion(inst, unsigned(j), &qd);
    }
    rtcCommitGeometry(inst);
    const unsigned id = rtcAttachGeometry(I.scene, inst);
    rtcReleaseGeometry(inst);
    if (I.moving.size() <= id) I.moving.resize(id + 1);
    I.moving[id] = m;
  }
  if (I.scene) rtcCommitScene(I.scene);
}

SweepScene::~SweepScene() = default;

int SweepScene::num_moving() const { return int(impl_->moving.size()); }

std::optional<SurfaceHit> SweepScene::FirstHit(const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                                               float near_m, float far_m, double t_s) const {
  std::optional<SurfaceHit> hit = world_.FirstHit(o, d, near_m, far_m);
  if (!impl_->scene) return hit;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // Only a moving agent nearer than the static hit can take its place.
  RTCRayHit rh = internal::MakeRayHit(o, d, near_m, hit ? float(hit->range_m) : far_m,
                                      impl_->RayTime(t_s));
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  SurfaceHit moving;
  impl_->Fill(rh.hit.instID[0], rh.hit.geomID, Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), d,
              rh.ray.time, rh.ray.tfar, moving);
  return moving;
}

void SweepScene::FirstHitPacket(const Eigen::Vector3f& o, std::span<const Eigen::Vector3f> dirs,
                                float near_m, float far_m, double t_s,
                                std::span<std::optional<SurfaceHit>> out) const {
  world_.FirstHitPacket(o, dirs, near_m, far_m, out);
  if (!impl_->scene) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const float tau = impl_->RayTime(t_s);
  const size_t n = std::min(dirs.size(), out.size());
  for (size_t base = 0; base < n; base += 16) {
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    const size_t m = std::min<size_t>(16, n - base);
    for (size_t i = 0; i < 16; ++i) {
      const size_t k = base + std::min(i, m - 1);
      valid[i] = i < m ? -1 : 0;
      internal::SetRayHit16Lane(rh, i, o, dirs[k], near_m,
                                out[k] ? float(out[k]->range_m) : far_m, tau);
    }
    rtcIntersect16(valid, impl_->scene, &context, &rh);
    for (size_t i = 0; i < m; ++i) {
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      SurfaceHit hit;
      impl_->Fill(rh.hit.instID[0][i], rh.hit.geomID[i],
                  Eigen::Vector3f(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]), dirs[base + i], tau,
                  rh.ray.tfar[i], hit);
      out[base + i] = hit;
    }
  }
}

int SweepScene::AllHits(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float far_m, double t_s,
                        std::span<SurfaceHit> out) const {
  if (!impl_->scene) return world_.AllHits(o, d, far_m, out);
  int n = 0;
  float near_m = 0.f;
  while (n < int(out.size())) {
    auto hit = FirstHit(o, d, near_m, far_m, t_s);
    if (!hit) break;
    out[size_t(n++)] = *hit;
    near_m = float(hit->range_m) + 1e-3f;
  }
  return n;
}

}  // namespace whiteout::sim
