#include "apps/register_clouds.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>

#include "sensors/formats/cloud_file.h"
#include "sensors/lidar/cloud_features.h"

namespace whiteout::apps {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

std::vector<double> PairingSchedule(double max_dist_m, double voxel_m) {
  // Halve the pairing distance per level down to the voxel: wide pairs pull a rough start
  // in, the last level pairs each point only with its own surface patch.
  std::vector<double> levels = {max_dist_m};
  while (levels.back() / 2.0 >= voxel_m && levels.size() < 4) levels.push_back(levels.back() / 2.0);
  return levels;
}

Result<RegisterOutput> RegisterCloudFiles(const RegisterOptions& o) {
  RegisterOutput out;
  tbb::task_arena arena(std::max(1, o.num_threads));
  auto t0 = Clock::now();
  auto source = sensors::ReadCloudFile(o.source);
  if (!source.ok()) return Error{"--source " + source.error().message};
  auto target = sensors::ReadCloudFile(o.target);
  if (!target.ok()) return Error{"--target " + target.error().message};
  out.read_ms = MsSince(t0);
  out.source_points = source->points.size();
  out.target_points = target->points.size();

  // Both clouds are shifted by the target's centroid (float32 features keep their
  // precision for clouds in map or UTM coordinates) and the transform is shifted back.
  t0 = Clock::now();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : target->points) c += p;
  c /= static_cast<double>(target->points.size());
  const geometry::SE3 shift(geometry::SO3(), c);
  lidar::CloudFeatureConfig fc;
  fc.voxel_size_m = o.voxel_m;
  fc.neighbour_radius_voxels = o.neighbour_radius_voxels;
  Result<cloud::PointCloud> fs = Error{""}, ft = Error{""};
  arena.execute([&] {
    fs = lidar::CloudFeatures(source->points, c, fc);
    ft = lidar::CloudFeatures(target->points, c, fc);
  });
  if (!fs.ok()) return Error{"--source '" + o.source.string() + "': " + fs.error().message};
  if (!ft.ok()) return Error{"--target '" + o.target.string() + "': " + ft.error().message};
  out.features_ms = MsSince(t0);
  out.source_features = fs->size();
  out.target_features = ft->size();

  t0 = Clock::now();
  estimation::ScanRegistrationConfig rc;
  rc.cost = o.cost;
  rc.max_pairing_dist_m = o.schedule_m.empty() ? PairingSchedule(o.max_dist_m, o.voxel_m) : o.schedule_m;
  rc.loss = o.loss;
  rc.max_iterations_per_level = o.max_iterations;
  rc.num_threads = o.num_threads;
  rc.coarse_source_stride = o.coarse_source_stride;
  auto r = estimation::RegisterScans(rc, *fs, *ft, shift.Inverse() * o.T_ts_init * shift);
  if (!r.ok()) return r.error();
  out.register_ms = MsSince(t0);
  out.registration = *r;
  out.registration.T_ts = shift * r->T_ts * shift.Inverse();
  return out;
}

}  // namespace whiteout::apps
