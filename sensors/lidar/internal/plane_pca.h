// Planarity from the covariance of a neighbourhood: score s = 1 - lmin / lmax and the
// normal = eigenvector of lmin (the paper's definition).
#pragma once

#include <Eigen/Core>

namespace whiteout::lidar::internal {

struct PlaneFit {
  float score = 0.0f;   // 1 - lmin / lmax; 0 when degenerate
  float spread = 0.0f;  // lmid / lmax: near 0 for a single scan line, whose normal is arbitrary
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
};

// Running sums of offsets d = p - q from a query point q. Offsets are at most the
// neighbourhood radius, so float sums of a few thousand keep ~1e-7 relative precision:
// far below the lmin of any real surface, and twice as fast to accumulate as double.
struct NeighbourMoments {
  int count = 0;
  float sx = 0, sy = 0, sz = 0;
  float sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;

  void Add(float dx, float dy, float dz) {
    ++count;
    sx += dx; sy += dy; sz += dz;
    sxx += dx * dx; sxy += dx * dy; sxz += dx * dz;
    syy += dy * dy; syz += dy * dz; szz += dz * dz;
  }
};

// Adds every point i < count with |p_i - q|^2 <= r2 (p_i = (x[i], y[i], z[i])) to `m`,
// four at a time with SSE where available. x, y and z must be readable (finite values)
// up to count rounded up to a multiple of 4: the last group's extra lanes are masked.
void AccumulateWithinRadius(const float* x, const float* y, const float* z, int count, float qx, float qy,
                            float qz, float r2, NeighbourMoments* m);

// A run of points as x, y, z arrays (the same readable-slack rule as above).
struct CoordSpan {
  const float* x;
  const float* y;
  const float* z;
  int count;
};

// The same over several spans, with one reduction at the end: a kept point's neighbours
// come from up to 27 short runs, and per-run reductions would cost more than the sums.
// Eight lanes at a time (AVX2 and FMA) on processors that have them, chosen once at run
// time; four (SSE2) otherwise. The set of points summed is the same; the sums' rounding
// differs in the last bits.
void AccumulateWithinRadius(const CoordSpan* spans, int num_spans, float qx, float qy, float qz, float r2,
                            NeighbourMoments* m);

// The two paths on their own (tests): the SSE2 one always exists where SSE2 does; the AVX2
// one returns false, leaving m alone, on a processor without AVX2 and FMA.
void AccumulateWithinRadiusSse2(const CoordSpan* spans, int num_spans, float qx, float qy, float qz,
                                float r2, NeighbourMoments* m);
bool AccumulateWithinRadiusAvx2(const CoordSpan* spans, int num_spans, float qx, float qy, float qz,
                                float r2, NeighbourMoments* m);

// The neighbourhood covariance's eigenvalues (Newton's method on its characteristic
// polynomial) and the normal from the kernel of C - lmin I.
PlaneFit FitPlane(const NeighbourMoments& m);

// The eigenvalue solver on its own (tests): ascending eigenvalues of a symmetric positive
// semi-definite matrix.
Eigen::Vector3d SymmetricPsdEigenvaluesForTest(const Eigen::Matrix3d& c);

}  // namespace whiteout::lidar::internal
