#include "sensors/lidar/internal/plane_pca.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace whiteout::lidar::internal {

void AccumulateWithinRadius(const float* x, const float* y, const float* z, int count, float qx, float qy,
                            float qz, float r2, NeighbourMoments* m) {
  const CoordSpan span{x, y, z, count};
  AccumulateWithinRadius(&span, 1, qx, qy, qz, r2, m);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define WHITEOUT_HAVE_AVX2_PATH 1

namespace {

bool CpuHasAvx2Fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

__attribute__((target("avx2,fma"))) float Sum8(__m256 v) {
  alignas(32) float a[8];
  _mm256_store_ps(a, v);
  return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
}

__attribute__((target("avx2,fma"))) void AccumulateAvx2(const CoordSpan* spans, int num_spans, float qx,
                                                        float qy, float qz, float r2,
                                                        NeighbourMoments* m) {
  const __m256 vqx = _mm256_set1_ps(qx), vqy = _mm256_set1_ps(qy), vqz = _mm256_set1_ps(qz),
               vr2 = _mm256_set1_ps(r2);
  const __m256i lane = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
  __m256i n = _mm256_setzero_si256();
  __m256 sx = _mm256_setzero_ps(), sy = sx, sz = sx, sxx = sx, sxy = sx, sxz = sx, syy = sx, syz = sx,
         szz = sx;
  for (int s = 0; s < num_spans; ++s) {
    const float* x = spans[s].x;
    const float* y = spans[s].y;
    const float* z = spans[s].z;
    const int count = spans[s].count;
    const __m256i vcount = _mm256_set1_epi32(count);
    for (int i = 0; i < count; i += 8) {
      // The caller guarantees only count rounded up to 4 readable: a last group of at most
      // four loads half a register and leaves the upper lanes zero (masked below anyway).
      __m256 px, py, pz;
      if (count - i > 4) {
        px = _mm256_loadu_ps(x + i);
        py = _mm256_loadu_ps(y + i);
        pz = _mm256_loadu_ps(z + i);
      } else {
        px = _mm256_castps128_ps256(_mm_loadu_ps(x + i));
        py = _mm256_castps128_ps256(_mm_loadu_ps(y + i));
        pz = _mm256_castps128_ps256(_mm_loadu_ps(z + i));
        px = _mm256_insertf128_ps(px, _mm_setzero_ps(), 1);
        py = _mm256_insertf128_ps(py, _mm_setzero_ps(), 1);
        pz = _mm256_insertf128_ps(pz, _mm_setzero_ps(), 1);
      }
      const __m256 dx = _mm256_sub_ps(px, vqx), dy = _mm256_sub_ps(py, vqy), dz = _mm256_sub_ps(pz, vqz);
      const __m256 d2 = _mm256_fmadd_ps(dz, dz, _mm256_fmadd_ps(dy, dy, _mm256_mul_ps(dx, dx)));
      const __m256 valid =
          _mm256_castsi256_ps(_mm256_cmpgt_epi32(vcount, _mm256_add_epi32(lane, _mm256_set1_epi32(i))));
      const __m256 in = _mm256_and_ps(_mm256_cmp_ps(d2, vr2, _CMP_LE_OQ), valid);
      const __m256 mx = _mm256_and_ps(in, dx), my = _mm256_and_ps(in, dy), mz = _mm256_and_ps(in, dz);
      n = _mm256_sub_epi32(n, _mm256_castps_si256(in));  // lanes in the ball are all ones = -1
      sx = _mm256_add_ps(sx, mx);
      sy = _mm256_add_ps(sy, my);
      sz = _mm256_add_ps(sz, mz);
      sxx = _mm256_fmadd_ps(mx, mx, sxx);
      sxy = _mm256_fmadd_ps(mx, my, sxy);
      sxz = _mm256_fmadd_ps(mx, mz, sxz);
      syy = _mm256_fmadd_ps(my, my, syy);
      syz = _mm256_fmadd_ps(my, mz, syz);
      szz = _mm256_fmadd_ps(mz, mz, szz);
    }
  }
  alignas(32) int32_t c[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(c), n);
  m->count += ((c[0] + c[1]) + (c[2] + c[3])) + ((c[4] + c[5]) + (c[6] + c[7]));
  m->sx += Sum8(sx); m->sy += Sum8(sy); m->sz += Sum8(sz);
  m->sxx += Sum8(sxx); m->sxy += Sum8(sxy); m->sxz += Sum8(sxz);
  m->syy += Sum8(syy); m->syz += Sum8(syz); m->szz += Sum8(szz);
}

}  // namespace
#endif

bool AccumulateWithinRadiusAvx2(const CoordSpan* spans, int num_spans, float qx, float qy, float qz,
                                float r2, NeighbourMoments* m) {
#if defined(WHITEOUT_HAVE_AVX2_PATH)
  if (!CpuHasAvx2Fma()) return false;
  AccumulateAvx2(spans, num_spans, qx, qy, qz, r2, m);
  return true;
#else
  return false;
#endif
}

void AccumulateWithinRadius(const CoordSpan* spans, int num_spans, float qx, float qy, float qz, float r2,
                            NeighbourMoments* m) {
  if (AccumulateWithinRadiusAvx2(spans, num_spans, qx, qy, qz, r2, m)) return;
  AccumulateWithinRadiusSse2(spans, num_spans, qx, qy, qz, r2, m);
}

void AccumulateWithinRadiusSse2(const CoordSpan* spans, int num_spans, float qx, float qy, float qz,
                                float r2, NeighbourMoments* m) {
#if defined(__SSE2__)
  const __m128 vqx = _mm_set1_ps(qx), vqy = _mm_set1_ps(qy), vqz = _mm_set1_ps(qz), vr2 = _mm_set1_ps(r2);
  const __m128i lane = _mm_set_epi32(3, 2, 1, 0);
  __m128i n = _mm_setzero_si128();
  __m128 sx = _mm_setzero_ps(), sy = sx, sz = sx, sxx = sx, sxy = sx, sxz = sx, syy = sx, syz = sx, szz = sx;
  for (int s = 0; s < num_spans; ++s) {
    const float* x = spans[s].x;
    const float* y = spans[s].y;
    const float* z = spans[s].z;
    const int count = spans[s].count;
    const __m128i vcount = _mm_set1_epi32(count);
    // Whole groups of four; the last group masks the lanes past count (the caller
    // guarantees they are readable), so short spans need no scalar tail.
    for (int i = 0; i < count; i += 4) {
      const __m128 dx = _mm_sub_ps(_mm_loadu_ps(x + i), vqx);
      const __m128 dy = _mm_sub_ps(_mm_loadu_ps(y + i), vqy);
      const __m128 dz = _mm_sub_ps(_mm_loadu_ps(z + i), vqz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      const __m128 valid = _mm_castsi128_ps(_mm_cmplt_epi32(_mm_add_epi32(lane, _mm_set1_epi32(i)), vcount));
      const __m128 in = _mm_and_ps(_mm_cmple_ps(d2, vr2), valid);
      const __m128 mx = _mm_and_ps(in, dx), my = _mm_and_ps(in, dy), mz = _mm_and_ps(in, dz);
      n = _mm_sub_epi32(n, _mm_castps_si128(in));  // lanes in the ball are all ones = -1
      sx = _mm_add_ps(sx, mx);
      sy = _mm_add_ps(sy, my);
      sz = _mm_add_ps(sz, mz);
      sxx = _mm_add_ps(sxx, _mm_mul_ps(mx, mx));
      sxy = _mm_add_ps(sxy, _mm_mul_ps(mx, my));
      sxz = _mm_add_ps(sxz, _mm_mul_ps(mx, mz));
      syy = _mm_add_ps(syy, _mm_mul_ps(my, my));
      syz = _mm_add_ps(syz, _mm_mul_ps(my, mz));
      szz = _mm_add_ps(szz, _mm_mul_ps(mz, mz));
    }
  }
  auto sum = [](__m128 v) {
    alignas(16) float a[4];
    _mm_store_ps(a, v);
    return (a[0] + a[1]) + (a[2] + a[3]);
  };
  alignas(16) int32_t c[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(c), n);
  m->count += (c[0] + c[1]) + (c[2] + c[3]);
  m->sx += sum(sx); m->sy += sum(sy); m->sz += sum(sz);
  m->sxx += sum(sxx); m->sxy += sum(sxy); m->sxz += sum(sxz);
  m->syy += sum(syy); m->syz += sum(syz); m->szz += sum(szz);
#else
  for (int s = 0; s < num_spans; ++s) {
    for (int i = 0; i < spans[s].count; ++i) {
      const float dx = spans[s].x[i] - qx, dy = spans[s].y[i] - qy, dz = spans[s].z[i] - qz;
      if (dx * dx + dy * dy + dz * dz <= r2) m->Add(dx, dy, dz);
    }
  }
#endif
}

namespace {

// Ascending eigenvalues of a symmetric positive semi-definite 3x3 matrix without
// trigonometry: its characteristic polynomial p(x) = det(C - x I) = -x^3 + c2 x^2 - c1 x + c0
// is positive, decreasing and convex from 0 to the smallest root (p'' > 0 below
// trace / 3 >= lmin), so Newton's method from 0 climbs to lmin monotonically and fast; the
// other two are the roots of the quadratic left when it is divided out. Repeated roots (a
// line's two small ones, a disc's two large ones, a sphere) are ill-conditioned in the
// polynomial's coefficients and come out to ~1e-8 (double) or ~1e-5 (triple) of lmax, far
// below what the score and spread resolve; where lmin is repeated the normal is arbitrary.
Eigen::Vector3d SymmetricPsdEigenvalues(const Eigen::Matrix3d& c) {
  const double c2 = c(0, 0) + c(1, 1) + c(2, 2);
  const double c1 = c(0, 0) * c(1, 1) - c(0, 1) * c(0, 1) + c(0, 0) * c(2, 2) - c(0, 2) * c(0, 2) +
                    c(1, 1) * c(2, 2) - c(1, 2) * c(1, 2);
  const double c0 = c.determinant();
  double x = 0.0;
  // c1 (the sum of the eigenvalues' pairwise products) at rounding level: two are zero (an
  // exact line, a point), and Newton's first step c0 / c1 is noise over noise.
  bool ok = c2 > 0.0 && c1 > 1e-12 * c2 * c2;
  if (ok && c0 > 0.0) {
    for (int i = 0; i < 32; ++i) {
      const double p = ((-x + c2) * x - c1) * x + c0;
      const double dp = (-3.0 * x + 2.0 * c2) * x - c1;
      if (!(dp < 0.0)) break;
      const double step = -p / dp;
      // Quadratic convergence: after a step this small the error left is its square.
      if (!(step > 1e-10 * c2)) break;
      x += step;
    }
    ok = x <= c2 / 3.0;
  }
  if (ok) {
    const double s = c2 - x, q = std::max(0.0, c1 - x * s);  // the other two: sum, product
    const double hi = 0.5 * (s + std::sqrt(std::max(0.0, s * s - 4.0 * q)));
    const double mid = hi > 0.0 ? std::min(hi, q / hi) : 0.0;  // q / hi: no cancellation
    return {std::min(x, mid), std::max(x, mid), hi};
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

}  // namespace

Eigen::Vector3d SymmetricPsdEigenvaluesForTest(const Eigen::Matrix3d& c) { return SymmetricPsdEigenvalues(c); }

PlaneFit FitPlane(const NeighbourMoments& m) {
  PlaneFit fit;
  if (m.count < 3) return fit;
  const double inv = 1.0 / m.count;
  const double mx = double(m.sx) * inv, my = double(m.sy) * inv, mz = double(m.sz) * inv;
  Eigen::Matrix3d c;
  c(0, 0) = double(m.sxx) * inv - mx * mx;
  c(0, 1) = c(1, 0) = double(m.sxy) * inv - mx * my;
  c(0, 2) = c(2, 0) = double(m.sxz) * inv - mx * mz;
  c(1, 1) = double(m.syy) * inv - my * my;
  c(1, 2) = c(2, 1) = double(m.syz) * inv - my * mz;
  c(2, 2) = double(m.szz) * inv - mz * mz;
  const Eigen::Vector3d l = SymmetricPsdEigenvalues(c);  // ascending
  if (!(l(2) > 0.0)) return fit;
  const double lmin = std::max(l(0), 0.0);
  fit.score = static_cast<float>(1.0 - lmin / l(2));
  fit.spread = static_cast<float>(std::max(l(1), 0.0) / l(2));
  // Only the normal is needed: the kernel of C - l0 I is along the largest cross product
  // of two of its rows (what the full solver does for each of the three vectors).
  Eigen::Matrix3d a = c;
  a.diagonal().array() -= l(0);
  const Eigen::Vector3d k0 = a.row(0).cross(a.row(1)), k1 = a.row(0).cross(a.row(2)),
                        k2 = a.row(1).cross(a.row(2));
  const double n0 = k0.squaredNorm(), n1 = k1.squaredNorm(), n2 = k2.squaredNorm();
  const Eigen::Vector3d& k = n0 >= n1 ? (n0 >= n2 ? k0 : k2) : (n1 >= n2 ? k1 : k2);
  const double kn = std::max({n0, n1, n2});
  if (kn > 0.0) {
    fit.normal = (k / std::sqrt(kn)).cast<float>();
  } else {  // C - l0 I of rank < 2 (two or three equal eigenvalues): any vector will do
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(c);
    fit.normal = es.eigenvectors().col(0).cast<float>().normalized();
  }
  return fit;
}

}  // namespace whiteout::lidar::internal
