// Configuration of lidar preprocessing, with the paper's defaults.
#pragma once

namespace whiteout::lidar {

struct LidarPreprocessConfig {
  double max_range_m = 60.0;   // crop: points farther than this are dropped first
  double voxel_size_m = 0.3;   // downsampling voxel; the point nearest its centre is kept
  // PCA neighbourhood of a kept point: every point of the cropped raw scan within this
  // radius. 0.6 m (two voxels) still sees two or more beams on surfaces out to a few tens
  // of metres on a 128-beam sensor, where 0.3 m often sees a single scan line, whose
  // "plane" normal is arbitrary about the line.
  double neighbour_radius_m = 0.6;
  // Cost bound: a neighbour-grid cell holding more points than this contributes an even
  // subsample (every k-th point in scan order). Only cells near the sensor are that dense.
  int max_samples_per_cell = 32;
  int min_neighbours = 6;      // fewer raw neighbours (including the point): no PCA, dropped
  // Also required: lmid / lmax >= this. A neighbourhood on a single scan line (far ground,
  // where rings are farther apart than the radius) has score ~1 but an arbitrary normal
  // about the line, and top-N selection by score would prefer exactly those. 0.02 (an
  // in-plane spread of at least 0.14 x the along-line spread) rejects lines with a few
  // cm of noise and keeps every two-beam patch. 0 gives the paper's filter alone.
  double min_spread_ratio = 0.02;
  double min_score = 0.95;     // keep points with s = 1 - lmin / lmax >= this
  // Keep at most this many, best scores first. The paper text says 20,000 (its config file
  // 10,000 in a first stage); 10,000 best-scored points on a simulated street at 13 m/s were
  // nearly all road and facades parallel to it, leaving forward motion unobservable.
  int max_points = 20000;
  // Over the cap, keep each orientation's share: upright structure (normal within 30 deg of
  // horizontal) and the rest (ground, roofs) each capped in proportion to how many passed the
  // filters, best scores first within each. Scores alone favour the ground, the most planar
  // surface there is: on a simulated city street the capped submaps kept 2-34 % of the
  // upright points a radar sees at its own height, and radar-to-lidar lost the map there.
  // false: the best max_points by score whatever their orientation (the paper's rule).
  bool cap_by_orientation = true;
};

}  // namespace whiteout::lidar
