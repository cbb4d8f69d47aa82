#include "sensors/lidar/internal/plane_pca.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace whiteout::lidar::internal {
namespace {

TEST_CASE("an exact plane scores 1 with its normal; a cube scores near 0") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  const Eigen::Vector3f n = Eigen::Vector3f(1, 2, 3).normalized();
  const Eigen::Vector3f a = n.unitOrthogonal(), b = n.cross(a);
  NeighbourMoments plane, cube;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f p = u(rng) * a + u(rng) * b + Eigen::Vector3f(0.2f, -0.1f, 0.05f);
    plane.Add(p.x(), p.y(), p.z());
    cube.Add(u(rng), u(rng), u(rng));
  }
  const PlaneFit fp = FitPlane(plane);
  CHECK(fp.score > 0.9999f);
  CHECK(std::abs(fp.normal.dot(n)) > 0.9999f);
  CHECK(fp.spread > 0.9f);
  const PlaneFit fc = FitPlane(cube);
  CHECK(fc.score < 0.2f);
}

TEST_CASE("a single scan line scores high but has almost no spread") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  NeighbourMoments line;
  for (int i = 0; i < 500; ++i) line.Add(u(rng), noise(rng), noise(rng));
  const PlaneFit f = FitPlane(line);
  CHECK(f.score > 0.99f);  // the paper's score alone cannot tell a line from a plane
  CHECK(f.spread < 0.01f);
}

TEST_CASE("a noisy plane's score follows lmin / lmax") {
  // Uniform in a 1 m square (variance 1/12) with Gaussian noise sigma along the normal:
  // s = 1 - sigma^2 / (1/12).
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  NeighbourMoments m;
  for (int i = 0; i < 20000; ++i) m.Add(u(rng), u(rng), noise(rng));
  const PlaneFit f = FitPlane(m);
  CHECK(f.score == doctest::Approx(1.0 - 0.0025 * 12.0).epsilon(0.01));
  CHECK(std::abs(f.normal.z()) > 0.999f);
}

TEST_CASE("a repeated smallest eigenvalue still gives a unit normal orthogonal to the spread") {
  // Covariance diag(a, b, b): any unit vector in the y-z plane is a valid normal.
  NeighbourMoments m;
  for (float s : {-1.0f, 1.0f}) {
    m.Add(s, 0.0f, 0.0f);
    m.Add(0.0f, 0.1f * s, 0.0f);
    m.Add(0.0f, 0.0f, 0.1f * s);
  }
  const PlaneFit f = FitPlane(m);
  CHECK(f.score > 0.98f);
  CHECK(f.normal.norm() == doctest::Approx(1.0f).epsilon(1e-5));
  CHECK(std::abs(f.normal.x()) < 1e-4f);
}

TEST_CASE("the eigenvalues match Eigen's iterative solver on planes, lines, blobs and repeated roots") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    // C = Q diag(l) Q^T with spreads from an exact plane (lmin 0) to a sphere.
    const Eigen::Matrix3d Q = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                                  .toRotationMatrix();
    const double scale = std::pow(10.0, 2.0 * u(rng));
    Eigen::Vector3d l(1.0, std::pow(10.0, 3.0 * (u(rng) - 1.0) / 2.0), std::pow(10.0, 8.0 * (u(rng) - 1.0) / 2.0));
    if (k % 7 == 0) l(2) = 0.0;       // an exact plane
    if (k % 11 == 0) l(1) = l(2);     // a line: two equal small ones
    if (k % 13 == 0) l(1) = l(0);     // a disc: two equal large ones
    if (k % 17 == 0) l = Eigen::Vector3d::Ones();  // a sphere
    const Eigen::Matrix3d C = scale * Q * l.asDiagonal() * Q.transpose();
    const Eigen::Vector3d want = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues();
    const Eigen::Vector3d got = SymmetricPsdEigenvaluesForTest(C);
    CAPTURE(k);
    CHECK(got(0) <= got(1));
    CHECK(got(1) <= got(2));
    // A simple lmin (the normal's) to 1e-9 of lmax; repeated roots, ill-conditioned in the
    // polynomial, to 1e-5 (a triple one) of lmax: the score and spread need 1e-4.
    const bool separated = want(1) - want(0) > 1e-3 * want(2);
    CHECK(std::abs(got(0) - want(0)) <= (separated ? 1e-9 : 1e-5) * want(2));
    for (int i = 1; i < 3; ++i) CHECK(std::abs(got(i) - want(i)) <= 1e-5 * want(2));
    ++checked;
  }
  CHECK(checked == 20000);
}

TEST_CASE("plane fits of sampled neighbourhoods agree with the full eigen decomposition") {
  std::mt19937 rng(10);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int k = 0; k < 300; ++k) {
    const float thickness = std::pow(10.0f, -3.0f + 3.0f * (u(rng) + 0.5f));  // 1 mm to 1 m
    const Eigen::Matrix3f Q = Eigen::Quaternionf(Eigen::Vector4f(u(rng), u(rng), u(rng), u(rng)).normalized())
                                  .toRotationMatrix();
    NeighbourMoments m;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3f p = Q * Eigen::Vector3f(u(rng), 0.6f * u(rng), thickness * u(rng));
      m.Add(p.x(), p.y(), p.z());
      pts.push_back(p.cast<double>());
      mean += p.cast<double>();
    }
    mean /= double(pts.size());
    for (const auto& p : pts) sum += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(sum / double(pts.size()));
    const PlaneFit f = FitPlane(m);
    CAPTURE(thickness);
    const Eigen::Vector3d l = es.eigenvalues();
    CHECK(f.score == doctest::Approx(1.0 - l(0) / l(2)).epsilon(1e-4));
    CHECK(f.spread == doctest::Approx(l(1) / l(2)).epsilon(1e-4));
    CHECK(std::abs(f.normal.cast<double>().dot(es.eigenvectors().col(0))) > 1.0 - 1e-4);
  }
}

TEST_CASE("too few or coincident points are degenerate (score 0)") {
  NeighbourMoments two;
  two.Add(0, 0, 0);
  two.Add(1, 0, 0);
  CHECK(FitPlane(two).score == 0.0f);
  NeighbourMoments same;
  for (int i = 0; i < 5; ++i) same.Add(0, 0, 0);
  CHECK(FitPlane(same).score == 0.0f);
}

}  // namespace
}  // namespace whiteout::lidar::internal

namespace whiteout::lidar::internal {
namespace {

TEST_CASE("vectorized neighbour sums match the scalar definition") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int count : {0, 1, 3, 4, 7, 33, 200}) {
    // Readable slack past count, inside the ball: it must be masked out.
    std::vector<float> x(count + 3, 0.1f), y(count + 3, -0.2f), z(count + 3, 0.05f);
    for (int i = 0; i < count; ++i) x[i] = u(rng), y[i] = u(rng), z[i] = u(rng);
    const float qx = 0.1f, qy = -0.2f, qz = 0.05f, r2 = 0.6f * 0.6f;
    NeighbourMoments fast, ref;
    AccumulateWithinRadius(x.data(), y.data(), z.data(), count, qx, qy, qz, r2, &fast);
    for (int i = 0; i < count; ++i) {
      const float dx = x[i] - qx, dy = y[i] - qy, dz = z[i] - qz;
      if (dx * dx + dy * dy + dz * dz <= r2) ref.Add(dx, dy, dz);
    }
    // Each path on its own too, over the array split into two spans of odd lengths.
    const int half = count / 2;
    const CoordSpan spans[2] = {{x.data(), y.data(), z.data(), half},
                                {x.data() + half, y.data() + half, z.data() + half, count - half}};
    NeighbourMoments sse, avx;
    AccumulateWithinRadiusSse2(spans, 2, qx, qy, qz, r2, &sse);
    const bool have_avx2 = AccumulateWithinRadiusAvx2(spans, 2, qx, qy, qz, r2, &avx);
    MESSAGE("count " << count << ": AVX2 path " << (have_avx2 ? "run" : "not available"));
    for (const NeighbourMoments* got : {&fast, &sse, have_avx2 ? &avx : &sse}) {
      CHECK(got->count == ref.count);
      CHECK(got->sx == doctest::Approx(ref.sx).epsilon(1e-5));
      CHECK(got->sy == doctest::Approx(ref.sy).epsilon(1e-5));
      CHECK(got->sxy == doctest::Approx(ref.sxy).epsilon(1e-5));
      CHECK(got->syz == doctest::Approx(ref.syz).epsilon(1e-5));
      CHECK(got->szz == doctest::Approx(ref.szz).epsilon(1e-5));
    }
  }
}

}  // namespace
}  // namespace whiteout::lidar::internal
