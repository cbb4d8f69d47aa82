// whiteout register --source A --target B [--init T.txt] [--method gicp|point-to-plane]
//   [--voxel M] [--max-dist M] [--max-iterations N] [--threads N]
// Registers the source cloud to the target and prints T_target_source (4x4). Clouds are
// PLY, PCD, .xyz or float32 .bin (sensors/formats/cloud_file.h), read by the project's own
// reader; both are voxel-downsampled with PCA normals, then registered coarse to fine with
// a Cauchy loss (apps/register_clouds.h), plane-to-plane GICP by default (more accurate
// than point-to-plane on real and simulated pairs: BENCHMARKS.md). Nothing here uses
// Open3D.
#include <fmt/core.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <fstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "apps/register_clouds.h"
#include "core/base/result.h"
#include "core/geometry/se3.h"

namespace whiteout::apps {
namespace {

// 16 numbers, row-major, whitespace separated; the rotation block must be orthonormal.
Result<geometry::SE3> ReadInit(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{"--init '" + path + "': cannot open the file"};
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    try {
      size_t used = 0;
      v.push_back(std::stod(token, &used));
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      return Error{"--init '" + path + "': '" + token + "' is not a number"};
    }
  }
  if (v.size() != 16)
    return Error{"--init '" + path + "': expected 16 numbers (a 4x4 matrix), found " +
                 std::to_string(v.size())};
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<size_t>(4 * r + c)];
  if (!m.allFinite()) return Error{"--init '" + path + "': holds a non-finite value"};
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-6)
    return Error{"--init '" + path + "': the last row must be 0 0 0 1"};
  const Eigen::Matrix3d C = m.topLeftCorner<3, 3>();
  if ((C * C.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || C.determinant() < 0)
    return Error{"--init '" + path + "': the top-left 3x3 block is not a rotation"};
  return geometry::SE3::FromMatrix(m);
}

}  // namespace

int RunRegisterCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"source", true, true, "cloud to align: .ply, .pcd, .xyz or float32 .bin (KITTI/Boreas)"},
      {"target", true, true, "reference cloud, same formats"},
      {"init", true, false, "initial T_target_source: 16 numbers, row-major 4x4 (default identity)"},
      {"method", true, false, "gicp (plane-to-plane, default) or point-to-plane"},
      {"voxel", true, false, "downsampling voxel of both clouds in metres (default 0.3)"},
      {"max-dist", true, false, "pairing distance of the first, coarsest level in metres (default 1.0)"},
      {"max-iterations", true, false, "Gauss-Newton iterations per level at most (default 30)"},
      {"threads", true, false, "worker threads (default 1)"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "register: {}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("register", specs));
    return 0;
  }
  RegisterOptions o;
  o.source = *args->Get("source");
  o.target = *args->Get("target");
  const auto max_dist = args->GetDouble("max-dist", 1.0);
  const auto voxel = args->GetDouble("voxel", 0.3);
  const auto max_iter = args->GetInt("max-iterations", 30);
  const auto threads = args->GetInt("threads", 1);
  const std::string method = args->GetOr("method", "gicp");
  if (!max_dist.ok() || !(*max_dist > 0.0) || *max_dist > 100.0) {
    fmt::print(stderr, "register: --max-dist must be a number in (0, 100] metres\n");
    return 2;
  }
  // 1 cm .. 10 m: finer than the PCA of real lidar noise is pointless, coarser leaves
  // too few points; the voxel sets the last level's pairing distance, so <= --max-dist.
  if (!voxel.ok() || !(*voxel >= 0.01 && *voxel <= 10.0)) {
    fmt::print(stderr, "register: --voxel must be a number in [0.01, 10] metres\n");
    return 2;
  }
  if (*voxel > *max_dist) {
    fmt::print(stderr, "register: --voxel ({}) must not exceed --max-dist ({})\n", *voxel, *max_dist);
    return 2;
  }
  if (!max_iter.ok() || *max_iter < 1 || *max_iter > 10000) {
    fmt::print(stderr, "register: --max-iterations must be an integer in [1, 10000]\n");
    return 2;
  }
  if (!threads.ok() || *threads < 1 || *threads > 256) {
    fmt::print(stderr, "register: --threads must be an integer in [1, 256]\n");
    return 2;
  }
  if (method == "point-to-plane") {
    o.cost = estimation::RegistrationCost::kPointToPlane;
  } else if (method == "gicp") {
    o.cost = estimation::RegistrationCost::kPlaneToPlane;
  } else {
    fmt::print(stderr, "register: --method must be point-to-plane or gicp, not '{}'\n", method);
    return 2;
  }
  o.max_dist_m = *max_dist;
  o.voxel_m = *voxel;
  o.max_iterations = static_cast<int>(*max_iter);
  o.num_threads = static_cast<int>(*threads);
  if (const auto path = args->Get("init")) {
    auto T = ReadInit(*path);
    if (!T.ok()) {
      fmt::print(stderr, "register: {}\n", T.error().message);
      return 2;
    }
    o.T_ts_init = *T;
  }

  auto out = RegisterCloudFiles(o);
  if (!out.ok()) {
    fmt::print(stderr, "register: {}\n", out.error().message);
    return 1;
  }
  const auto& r = out->registration;
  const Eigen::Matrix4d T = r.T_ts.Matrix();
  for (int row = 0; row < 4; ++row)
    fmt::print("{:.9f} {:.9f} {:.9f} {:.9f}\n", T(row, 0), T(row, 1), T(row, 2), T(row, 3));
  fmt::print(stderr,
             "register: {} + {} points, {} + {} features at {} m; {} iterations{}, {} of {} source "
             "features matched ({:.1f}%), rmse {:.4f} m; read {:.1f} ms, features {:.1f} ms, "
             "registration {:.1f} ms\n",
             out->source_points, out->target_points, out->source_features, out->target_features,
             o.voxel_m, r.iterations, r.converged ? " (converged)" : " (not converged)",
             r.num_matched, r.num_source,
             100.0 * static_cast<double>(r.num_matched) / static_cast<double>(r.num_source), r.rmse_m,
             out->read_ms, out->features_ms, out->register_ms);
  return 0;
}

}  // namespace whiteout::apps
