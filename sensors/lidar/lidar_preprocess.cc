#include "sensors/lidar/lidar_preprocess.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sensors/lidar/internal/plane_pca.h"
#include "sensors/lidar/internal/voxel_hash_index.h"

namespace whiteout::lidar {

using internal::PackVoxel;
using internal::VoxelCoord;
using internal::VoxelHashIndex;

Status ValidateConfig(const LidarPreprocessConfig& c) {
  auto bad = [](const std::string& what) { return Error{"lidar preprocessing config: " + what}; };
  if (!(c.max_range_m > 0.0)) return bad("max_range_m must be > 0");
  if (!(c.voxel_size_m > 0.0)) return bad("voxel_size_m must be > 0");
  if (!(c.neighbour_radius_m > 0.0)) return bad("neighbour_radius_m must be > 0");
  if (c.max_range_m / c.voxel_size_m > 1e6 || c.max_range_m / c.neighbour_radius_m > 1e6)
    return bad("max_range_m is too large for the voxel size (over a million voxels across)");
  if (!(c.min_spread_ratio >= 0.0 && c.min_spread_ratio < 1.0)) return bad("min_spread_ratio must be in [0, 1)");
  if (c.min_neighbours < 3) return bad("min_neighbours must be >= 3");
  if (c.max_points < 0) return bad("max_points must be >= 0");
  if (c.max_samples_per_cell < 1) return bad("max_samples_per_cell must be >= 1");
  return Ok{};
}

struct LidarPreprocessor::Scratch {
  std::vector<int32_t> cropped;        // indices into the scan of points within range
  std::vector<int32_t> cell_of;        // neighbour-grid cell id of each cropped point
  std::vector<int32_t> cell_start;     // cells' ranges in `sorted`, size cells + 1
  std::vector<Eigen::Vector3f> sorted; // cropped points grouped by neighbour-grid cell
  std::vector<int32_t> best;           // per voxel: cropped index nearest the centre
  std::vector<float> best_d2;
  std::vector<int32_t> voxel_of;       // voxel id of each cropped point
  std::vector<internal::PlaneFit> fits;
  std::vector<int32_t> selected;
  std::vector<int32_t> group_start;   // kept voxels grouped by neighbour-grid cell
  std::vector<int32_t> grouped;
  std::vector<int32_t> cursor;
  VoxelHashIndex cells, voxels;
};

LidarPreprocessor::LidarPreprocessor(LidarPreprocessConfig config)
    : config_(config), scratch_(std::make_unique<Scratch>()) {}
LidarPreprocessor::~LidarPreprocessor() = default;
LidarPreprocessor::LidarPreprocessor(LidarPreprocessor&&) noexcept = default;
LidarPreprocessor& LidarPreprocessor::operator=(LidarPreprocessor&&) noexcept = default;

Result<cloud::PointCloud> LidarPreprocessor::Process(const boreas::LidarScan& scan) {
  if (Status s = ValidateConfig(config_); !s) return s.error();
  const std::string where = "lidar scan " + std::to_string(scan.stamp_us) + ": ";
  if (scan.points.empty()) return Error{where + "empty scan (no points)"};
  const size_t n_raw = scan.points.size();
  if (n_raw > size_t(INT32_MAX / 2)) return Error{where + "too many points"};
  Scratch& s = *scratch_;

  // 1. Validate and crop.
  const float max_r2 = static_cast<float>(config_.max_range_m * config_.max_range_m);
  s.cropped.clear();
  for (size_t i = 0; i < n_raw; ++i) {
    const auto& p = scan.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.t))
      return Error{where + "point " + std::to_string(i) + " is not finite"};
    if (p.x * p.x + p.y * p.y + p.z * p.z <= max_r2) s.cropped.push_back(static_cast<int32_t>(i));
  }
  cloud::PointCloud out;
  out.stamp_us = scan.stamp_us;
  const size_t n = s.cropped.size();
  if (n == 0) return out;

  // 2. Neighbour grid (cell = search radius, so a 3x3x3 block holds every point within
  //    the radius), stored as a counting sort of the cropped points by cell.
  const float radius = static_cast<float>(config_.neighbour_radius_m);
  const float inv_cell = 1.0f / radius;
  s.cells.Reset(n / 4 + 16);
  s.cell_of.resize(n);
  int32_t num_cells = 0;
  for (size_t k = 0; k < n; ++k) {
    const auto& p = scan.points[s.cropped[k]];
    const uint64_t key = PackVoxel(VoxelCoord(p.x, inv_cell), VoxelCoord(p.y, inv_cell), VoxelCoord(p.z, inv_cell));
    const int32_t id = s.cells.FindOrInsert(key, num_cells);
    if (id == num_cells) ++num_cells;
    s.cell_of[k] = id;
  }
  s.cell_start.assign(size_t(num_cells) + 1, 0);
  for (size_t k = 0; k < n; ++k) ++s.cell_start[s.cell_of[k] + 1];
  for (int32_t c = 0; c < num_cells; ++c) s.cell_start[c + 1] += s.cell_start[c];
  s.sorted.resize(n);
  {
    // Scatter using best[] as a temporary cursor array.
    s.best.assign(s.cell_start.begin(), s.cell_start.end() - 1);
    for (size_t k = 0; k < n; ++k) {
      const auto& p = scan.points[s.cropped[k]];
      s.sorted[s.best[s.cell_of[k]]++] = Eigen::Vector3f(p.x, p.y, p.z);
    }
  }

  // 3. Voxel downsampling: per voxel, the cropped point nearest the voxel centre.
  const float voxel = static_cast<float>(config_.voxel_size_m);
  const float inv_voxel = 1.0f / voxel;
  s.voxels.Reset(n / 4 + 16);
  s.best.clear();
  s.best_d2.clear();
  for (size_t k = 0; k < n; ++k) {
    const auto& p = scan.points[s.cropped[k]];
    const int32_t ix = VoxelCoord(p.x, inv_voxel), iy = VoxelCoord(p.y, inv_voxel), iz = VoxelCoord(p.z, inv_voxel);
    const float dx = p.x - (ix + 0.5f) * voxel, dy = p.y - (iy + 0.5f) * voxel, dz = p.z - (iz + 0.5f) * voxel;
    const float d2 = dx * dx + dy * dy + dz * dz;
    const int32_t next = static_cast<int32_t>(s.best.size());
    const int32_t id = s.voxels.FindOrInsert(PackVoxel(ix, iy, iz), next);
    if (id == next) {
      s.best.push_back(static_cast<int32_t>(k));
      s.best_d2.push_back(d2);
    } else if (d2 < s.best_d2[id] || (d2 == s.best_d2[id] && int32_t(k) < s.best[id])) {
      s.best[id] = static_cast<int32_t>(k);
      s.best_d2[id] = d2;
    }
  }
  const size_t num_kept = s.best.size();

  // 4. PCA over each kept point's raw neighbours within the radius. Kept points are
  //    grouped by neighbour-grid cell so each cell's 27 neighbouring cells are looked up
  //    once for all the kept points inside it.
  s.fits.resize(num_kept);
  s.group_start.assign(size_t(num_cells) + 1, 0);
  for (size_t v = 0; v < num_kept; ++v) ++s.group_start[s.cell_of[s.best[v]] + 1];
  for (int32_t c = 0; c < num_cells; ++c) s.group_start[c + 1] += s.group_start[c];
  s.grouped.resize(num_kept);
  s.cursor.assign(s.group_start.begin(), s.group_start.end() - 1);
  for (size_t v = 0; v < num_kept; ++v) s.grouped[s.cursor[s.cell_of[s.best[v]]]++] = static_cast<int32_t>(v);

  const float r2 = radius * radius;
  const int min_nb = config_.min_neighbours;
  const float min_spread = static_cast<float>(config_.min_spread_ratio);
  const int32_t cap = config_.max_samples_per_cell;
  tbb::parallel_for(tbb::blocked_range<int32_t>(0, num_cells, 64), [&](const tbb::blocked_range<int32_t>& range) {
    struct Span { int32_t begin, end, stride; int8_t ox, oy, oz; };
    Span spans[27];
    for (int32_t cell = range.begin(); cell != range.end(); ++cell) {
      const int32_t g0 = s.group_start[cell], g1 = s.group_start[cell + 1];
      if (g0 == g1) continue;
      const auto& q0 = scan.points[s.cropped[s.best[s.grouped[g0]]]];
      const int32_t ci[3] = {VoxelCoord(q0.x, inv_cell), VoxelCoord(q0.y, inv_cell), VoxelCoord(q0.z, inv_cell)};
      int num_spans = 0;
      for (int8_t ox = 0; ox < 3; ++ox)
        for (int8_t oy = 0; oy < 3; ++oy)
          for (int8_t oz = 0; oz < 3; ++oz) {
            const int32_t c = s.cells.Find(PackVoxel(ci[0] + ox - 1, ci[1] + oy - 1, ci[2] + oz - 1));
            if (c == VoxelHashIndex::kMissing) continue;
            const int32_t begin = s.cell_start[c], end = s.cell_start[c + 1];
            // Dense cells (near the sensor) are thinned evenly: the covariance of a few
            // dozen well-spread points is as good, and the cost stays bounded.
            const int32_t count = end - begin;
            spans[num_spans++] = {begin, end, count > cap ? (count + cap - 1) / cap : 1, ox, oy, oz};
          }
      for (int32_t g = g0; g < g1; ++g) {
        const int32_t v = s.grouped[g];
        const auto& q = scan.points[s.cropped[s.best[v]]];
        // Squared gap from q to the neighbouring cell on each side, per axis: cells the
        // ball cannot reach (about a quarter of the 27) are skipped.
        const float qc[3] = {q.x, q.y, q.z};
        float gap2[3][3];
        for (int a = 0; a < 3; ++a) {
          const float below = qc[a] - ci[a] * radius, above = (ci[a] + 1) * radius - qc[a];
          gap2[a][0] = below * below;
          gap2[a][1] = 0.0f;
          gap2[a][2] = above * above;
        }
        internal::NeighbourMoments m;
        for (int k = 0; k < num_spans; ++k) {
          const Span& sp = spans[k];
          if (gap2[0][sp.ox] + gap2[1][sp.oy] + gap2[2][sp.oz] > r2) continue;
          for (int32_t i = sp.begin; i < sp.end; i += sp.stride) {
            const Eigen::Vector3f& p = s.sorted[i];
            const float dx = p.x() - q.x, dy = p.y() - q.y, dz = p.z() - q.z;
            if (dx * dx + dy * dy + dz * dz <= r2) m.Add(dx, dy, dz);
          }
        }
        internal::PlaneFit fit;
        if (m.count >= min_nb) {
          fit = internal::FitPlane(m);
          if (fit.spread < min_spread) fit.score = -1.0f;
          // Orient towards the sensor so normals of one surface agree across scans.
          if (fit.normal.dot(Eigen::Vector3f(q.x, q.y, q.z)) > 0.0f) fit.normal = -fit.normal;
        } else {
          fit.score = -1.0f;
        }
        s.fits[v] = fit;
      }
    }
  });

  // 5. Score filter, then the best max_points by score (ties: lower index first).
  s.selected.clear();
  const float min_score = static_cast<float>(config_.min_score);
  for (size_t v = 0; v < num_kept; ++v)
    if (s.fits[v].score >= min_score) s.selected.push_back(static_cast<int32_t>(v));
  if (s.selected.size() > size_t(config_.max_points)) {
    auto better = [&](int32_t a, int32_t b) {
      return s.fits[a].score != s.fits[b].score ? s.fits[a].score > s.fits[b].score : s.best[a] < s.best[b];
    };
    std::nth_element(s.selected.begin(), s.selected.begin() + config_.max_points, s.selected.end(), better);
    s.selected.resize(config_.max_points);
  }
  // Input order, for deterministic and time-ordered-ish output.
  std::sort(s.selected.begin(), s.selected.end(), [&](int32_t a, int32_t b) { return s.best[a] < s.best[b]; });

  out.points.reserve(s.selected.size());
  for (int32_t v : s.selected) {
    const auto& p = scan.points[s.cropped[s.best[v]]];
    cloud::CloudPoint cp;
    cp.position = Eigen::Vector3f(p.x, p.y, p.z);
    cp.normal = s.fits[v].normal;
    cp.score = s.fits[v].score;
    cp.intensity = p.intensity;
    cp.dt_s = static_cast<double>(p.t);
    out.points.push_back(cp);
  }
  return out;
}

Result<cloud::PointCloud> PreprocessLidar(const boreas::LidarScan& scan, const LidarPreprocessConfig& config) {
  LidarPreprocessor preprocessor(config);
  return preprocessor.Process(scan);
}

}  // namespace whiteout::lidar
