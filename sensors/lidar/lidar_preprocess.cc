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

namespace {

// Neighbour-grid cells are `k` voxels wide (k = ceil(radius / voxel)), so voxels nest in
// cells and one sort by cell serves both the downsampling and the neighbour search.
int CellVoxels(const LidarPreprocessConfig& c) {
  return std::max(1, static_cast<int>(std::ceil(c.neighbour_radius_m / c.voxel_size_m - 1e-9)));
}

// Cells of 1, 2 or 4 voxels (the usual ones) divide by an arithmetic shift, which floors
// negative values too; an integer division per coordinate and point cost more than the
// rest of the cell-key pass.
inline int32_t FloorDiv(int32_t a, int32_t k) {
  switch (k) {
    case 1: return a;
    case 2: return a >> 1;
    case 4: return a >> 2;
    default: return a >= 0 ? a / k : -((-a + k - 1) / k);
  }
}

}  // namespace

Status ValidateConfig(const LidarPreprocessConfig& c) {
  auto bad = [](const std::string& what) { return Error{"lidar preprocessing config: " + what}; };
  if (!(c.max_range_m > 0.0)) return bad("max_range_m must be > 0");
  if (!(c.voxel_size_m > 0.0)) return bad("voxel_size_m must be > 0");
  if (!(c.neighbour_radius_m > 0.0)) return bad("neighbour_radius_m must be > 0");
  if (c.neighbour_radius_m > 4.0 * c.voxel_size_m) return bad("neighbour_radius_m must be <= 4 x voxel_size_m");
  if (c.max_range_m / c.voxel_size_m > 1e6) return bad("max_range_m is too large for the voxel size");
  if (!(c.min_spread_ratio >= 0.0 && c.min_spread_ratio < 1.0)) return bad("min_spread_ratio must be in [0, 1)");
  if (c.min_neighbours < 3) return bad("min_neighbours must be >= 3");
  if (c.max_samples_per_cell < 1) return bad("max_samples_per_cell must be >= 1");
  if (c.max_points < 0) return bad("max_points must be >= 0");
  return Ok{};
}

struct LidarPreprocessor::Scratch {
  std::vector<uint8_t> flag;             // per scan point: 0 out of range, 1 kept, 2 not finite
  std::vector<int32_t> cropped;          // scan indices of the points within range
  std::vector<uint64_t> cell_key;        // packed cell coordinates of each cropped point
  std::vector<Eigen::Vector3i> voxel;    // voxel coordinates of each cropped point
  std::vector<int32_t> cell_of;          // cell id of each cropped point
  std::vector<int32_t> cell_start;       // cells' ranges in the sorted arrays, size cells + 1
  std::vector<int32_t> cursor;           // counting sort: per chunk and cell, counts then cursors
  std::vector<Eigen::Vector3f> sorted;   // cropped points grouped by cell (input order within)
  std::vector<int32_t> sorted_index;     // their cropped indices
  std::vector<Eigen::Vector3i> sorted_voxel;  // and voxel coordinates
  // Per cell, an even subsample of at most max_samples_per_cell of its points (all of
  // them in most cells), as contiguous x, y, z arrays for the vectorized neighbour sums
  // (with 3 readable floats of slack at the end).
  std::vector<int32_t> thin_start;
  std::vector<float> thin_x, thin_y, thin_z;
  // Per cell, k^3 slots, one per voxel nested in it: the kept point and its plane fit.
  std::vector<int32_t> kept;             // cropped index, or -1 for an empty voxel
  std::vector<internal::PlaneFit> fits;
  std::vector<int32_t> selected;         // slots that pass the filter
  std::vector<int32_t> slot_at;          // per cropped point: its selected slot, or -1
  VoxelHashIndex cells;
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

  // 1. Validate and crop: per-point flags in parallel, then a sequential compaction that
  //    reports the first non-finite point.
  const float max_r2 = static_cast<float>(config_.max_range_m * config_.max_range_m);
  s.flag.resize(n_raw);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n_raw, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const auto& p = scan.points[i];
      const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.t);
      s.flag[i] = !finite ? 2 : (p.x * p.x + p.y * p.y + p.z * p.z <= max_r2 ? 1 : 0);
    }
  });
  s.cropped.clear();
  for (size_t i = 0; i < n_raw; ++i) {
    if (s.flag[i] == 2) return Error{where + "point " + std::to_string(i) + " is not finite"};
    if (s.flag[i]) s.cropped.push_back(static_cast<int32_t>(i));
  }
  cloud::PointCloud out;
  out.stamp_us = scan.stamp_us;
  const size_t n = s.cropped.size();
  if (n == 0) return out;

  // 2. Voxel coordinates and cell keys (parallel), then cell ids through the hash
  //    (sequential), then a stable counting sort of the points by cell.
  const float voxel = static_cast<float>(config_.voxel_size_m);
  const float inv_voxel = 1.0f / voxel;
  const int32_t k = CellVoxels(config_);
  s.voxel.resize(n);
  s.cell_key.resize(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const auto& p = scan.points[s.cropped[i]];
      const Eigen::Vector3i v(VoxelCoord(p.x, inv_voxel), VoxelCoord(p.y, inv_voxel), VoxelCoord(p.z, inv_voxel));
      s.voxel[i] = v;
      s.cell_key[i] = PackVoxel(FloorDiv(v.x(), k), FloorDiv(v.y(), k), FloorDiv(v.z(), k));
    }
  });
  s.cells.Reset(n / 8 + 16);
  s.cell_of.resize(n);
  int32_t num_cells = 0;
  // Consecutive points of a scan mostly share a cell: the last key's id is reused.
  uint64_t last_key = ~uint64_t{0};
  int32_t last_id = -1;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t key = s.cell_key[i];
    if (key != last_key) {
      last_id = s.cells.FindOrInsert(key, num_cells);
      if (last_id == num_cells) ++num_cells;
      last_key = key;
    }
    s.cell_of[i] = last_id;
  }
  // Counting sort in kSortChunks fixed chunks of the input: per-chunk counts (parallel),
  // offsets cell-major then chunk-minor (so it stays stable), scatter (parallel).
  constexpr size_t kSortChunks = 4;
  const size_t chunk = (n + kSortChunks - 1) / kSortChunks;
  const size_t nc = size_t(num_cells);
  s.cursor.assign(kSortChunks * nc, 0);
  tbb::parallel_for(size_t(0), kSortChunks, [&](size_t ch) {
    int32_t* count = s.cursor.data() + ch * nc;
    for (size_t i = ch * chunk; i < std::min(n, (ch + 1) * chunk); ++i) ++count[s.cell_of[i]];
  });
  s.cell_start.resize(nc + 1);
  int32_t running = 0;
  for (size_t c = 0; c < nc; ++c) {
    s.cell_start[c] = running;
    for (size_t ch = 0; ch < kSortChunks; ++ch) {
      const int32_t count = s.cursor[ch * nc + c];
      s.cursor[ch * nc + c] = running;
      running += count;
    }
  }
  s.cell_start[nc] = running;
  s.sorted.resize(n);
  s.sorted_index.resize(n);
  s.sorted_voxel.resize(n);
  tbb::parallel_for(size_t(0), kSortChunks, [&](size_t ch) {
    int32_t* cursor = s.cursor.data() + ch * nc;
    for (size_t i = ch * chunk; i < std::min(n, (ch + 1) * chunk); ++i) {
      const auto& p = scan.points[s.cropped[i]];
      const int32_t at = cursor[s.cell_of[i]]++;
      s.sorted[at] = Eigen::Vector3f(p.x, p.y, p.z);
      s.sorted_index[at] = static_cast<int32_t>(i);
      s.sorted_voxel[at] = s.voxel[i];
    }
  });

  const int32_t cap = config_.max_samples_per_cell;
  s.thin_start.resize(size_t(num_cells) + 1);
  s.thin_start[0] = 0;
  for (int32_t c = 0; c < num_cells; ++c) {
    const int32_t count = s.cell_start[c + 1] - s.cell_start[c];
    const int32_t stride = count > cap ? (count + cap - 1) / cap : 1;
    s.thin_start[c + 1] = s.thin_start[c] + (count + stride - 1) / stride;
  }
  // 3 floats of slack: the neighbour sums read whole groups of four.
  s.thin_x.assign(size_t(s.thin_start[num_cells]) + 3, 0.0f);
  s.thin_y.assign(size_t(s.thin_start[num_cells]) + 3, 0.0f);
  s.thin_z.assign(size_t(s.thin_start[num_cells]) + 3, 0.0f);
  tbb::parallel_for(tbb::blocked_range<int32_t>(0, num_cells, 256), [&](const tbb::blocked_range<int32_t>& r) {
    for (int32_t c = r.begin(); c != r.end(); ++c) {
      // Dense cells (near the sensor) are thinned evenly, every stride-th point in scan
      // order: the covariance of a few dozen well-spread points is as good, and the
      // neighbour sums stay bounded.
      const int32_t begin = s.cell_start[c], count = s.cell_start[c + 1] - begin;
      const int32_t stride = count > cap ? (count + cap - 1) / cap : 1;
      int32_t out_i = s.thin_start[c];
      for (int32_t i = begin; i < begin + count; i += stride, ++out_i) {
        s.thin_x[out_i] = s.sorted[i].x();
        s.thin_y[out_i] = s.sorted[i].y();
        s.thin_z[out_i] = s.sorted[i].z();
      }
    }
  });

  // 3. Per cell, in parallel: the point nearest each nested voxel's centre (voxel
  //    downsampling), then PCA of each kept point's raw neighbours within the radius.
  //    The cell's 27 neighbouring cells are looked up once for all its kept points.
  const int32_t slots = k * k * k;
  s.kept.assign(size_t(num_cells) * slots, -1);
  s.fits.resize(size_t(num_cells) * slots);
  const float radius = static_cast<float>(config_.neighbour_radius_m);
  const float r2 = radius * radius;
  const int min_nb = config_.min_neighbours;
  const float min_spread = static_cast<float>(config_.min_spread_ratio);
  tbb::parallel_for(tbb::blocked_range<int32_t>(0, num_cells, 64), [&](const tbb::blocked_range<int32_t>& range) {
    internal::CoordSpan spans[27];
    float best_d2[64];
    Eigen::Vector3f best_p[64];  // the kept points, local: no gather from the scan later
    for (int32_t cell = range.begin(); cell != range.end(); ++cell) {
      const int32_t c0 = s.cell_start[cell], c1 = s.cell_start[cell + 1];
      const Eigen::Vector3i& v0 = s.sorted_voxel[c0];
      const int32_t ci[3] = {FloorDiv(v0.x(), k), FloorDiv(v0.y(), k), FloorDiv(v0.z(), k)};
      int32_t* kept = s.kept.data() + size_t(cell) * slots;
      for (int32_t j = 0; j < slots; ++j) best_d2[j] = INFINITY;
      for (int32_t at = c0; at < c1; ++at) {
        const Eigen::Vector3i& v = s.sorted_voxel[at];
        const int32_t slot = ((v.x() - ci[0] * k) * k + (v.y() - ci[1] * k)) * k + (v.z() - ci[2] * k);
        const Eigen::Vector3f& p = s.sorted[at];
        const float dx = p.x() - (v.x() + 0.5f) * voxel, dy = p.y() - (v.y() + 0.5f) * voxel,
                    dz = p.z() - (v.z() + 0.5f) * voxel;
        const float d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < best_d2[slot]) {  // strict: ties keep the earlier point of the scan
          best_d2[slot] = d2;
          best_p[slot] = p;
          kept[slot] = s.sorted_index[at];
        }
      }

      // Every kept point's ball reaches nearly all of the 27 cells (cells are one radius
      // wide: about 98 % of them on real HDL-32 sweeps), so all of them are summed, the
      // distance test dropping the points beyond the ball.
      int num_spans = 0;
      for (int32_t ox = -1; ox <= 1; ++ox)
        for (int32_t oy = -1; oy <= 1; ++oy)
          for (int32_t oz = -1; oz <= 1; ++oz) {
            const int32_t c = s.cells.Find(PackVoxel(ci[0] + ox, ci[1] + oy, ci[2] + oz));
            if (c == VoxelHashIndex::kMissing) continue;
            const int32_t begin = s.thin_start[c];
            spans[num_spans++] = {s.thin_x.data() + begin, s.thin_y.data() + begin, s.thin_z.data() + begin,
                                  s.thin_start[c + 1] - begin};
          }

      for (int32_t slot = 0; slot < slots; ++slot) {
        if (kept[slot] < 0) continue;
        const Eigen::Vector3f& q = best_p[slot];
        internal::NeighbourMoments m;
        internal::AccumulateWithinRadius(spans, num_spans, q.x(), q.y(), q.z(), r2, &m);
        internal::PlaneFit fit;
        if (m.count >= min_nb) {
          fit = internal::FitPlane(m);
          if (fit.spread < min_spread) fit.score = -1.0f;
          // Orient towards the sensor so normals of one surface agree across scans.
          if (fit.normal.dot(q) > 0.0f) fit.normal = -fit.normal;
        } else {
          fit.score = -1.0f;
        }
        s.fits[size_t(cell) * slots + slot] = fit;
      }
    }
  });

  // 4. Score filter, then the best max_points by score (ties: earlier point first).
  s.selected.clear();
  const float min_score = static_cast<float>(config_.min_score);
  for (size_t j = 0; j < s.kept.size(); ++j)
    if (s.kept[j] >= 0 && s.fits[j].score >= min_score) s.selected.push_back(static_cast<int32_t>(j));
  if (s.selected.size() > size_t(config_.max_points)) {
    auto better = [&](int32_t a, int32_t b) {
      return s.fits[a].score != s.fits[b].score ? s.fits[a].score > s.fits[b].score : s.kept[a] < s.kept[b];
    };
    const size_t cap = size_t(config_.max_points);
    if (config_.cap_by_orientation) {
      // Upright first, then the rest; each class's quota in proportion to its size. (Order
      // within a class does not matter: ties are broken by index, and input order is
      // restored below.)
      const auto upright_end = std::partition(s.selected.begin(), s.selected.end(), [&](int32_t j) {
        return std::abs(s.fits[j].normal.z()) < cloud::kMaxUprightNormalZ;
      });
      const size_t upright = size_t(upright_end - s.selected.begin());
      const size_t rest = s.selected.size() - upright;
      const size_t keep_rest = std::min(
          rest, size_t(std::llround(double(cap) * double(rest) / double(s.selected.size()))));
      const size_t keep_upright = cap - keep_rest;  // <= upright: the quotas sum to cap < size
      std::nth_element(s.selected.begin(), s.selected.begin() + keep_upright, upright_end, better);
      std::nth_element(upright_end, upright_end + keep_rest, s.selected.end(), better);
      std::move(upright_end, upright_end + keep_rest, s.selected.begin() + keep_upright);
    } else {
      std::nth_element(s.selected.begin(), s.selected.begin() + cap, s.selected.end(), better);
    }
    s.selected.resize(cap);
  }
  // Input order (deterministic, and time-ordered when the scan is): kept cropped indices
  // are distinct, so placing each slot at its index and reading them in order sorts them.
  s.slot_at.assign(n, -1);
  for (int32_t j : s.selected) s.slot_at[s.kept[j]] = j;
  s.selected.clear();
  for (size_t i = 0; i < n; ++i)
    if (s.slot_at[i] >= 0) s.selected.push_back(s.slot_at[i]);

  out.points.resize(s.selected.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, s.selected.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t o = r.begin(); o != r.end(); ++o) {
      const int32_t j = s.selected[o];
      const auto& p = scan.points[s.cropped[s.kept[j]]];
      cloud::CloudPoint& cp = out.points[o];
      cp.position = Eigen::Vector3f(p.x, p.y, p.z);
      cp.normal = s.fits[j].normal;
      cp.score = s.fits[j].score;
      cp.intensity = p.intensity;
      cp.dt_s = static_cast<double>(p.t);
    }
  });
  return out;
}

Result<cloud::PointCloud> PreprocessLidar(const boreas::LidarScan& scan, const LidarPreprocessConfig& config) {
  LidarPreprocessor preprocessor(config);
  return preprocessor.Process(scan);
}

}  // namespace whiteout::lidar
