// whiteout register --source A.ply --target B.ply [--init T.txt] [--max-dist M]
//   [--max-iterations N]
// Point-to-plane ICP of the source cloud against the target; prints T_target_source (4x4).
// Open3D reads the clouds (any format it knows: PLY, PCD, XYZ...) and estimates target
// normals when the file has none.
#include <fmt/core.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/utility/Logging.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "core/base/result.h"
#include "core/cloud/voxel_hash_map.h"
#include "core/estimation/icp.h"
#include "core/geometry/se3.h"

namespace whiteout::apps {
namespace {

Result<open3d::geometry::PointCloud> ReadCloud(const std::string& path, const char* role) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Error{std::string(role) + " '" + path + "': no such file"};
  open3d::geometry::PointCloud pcd;
  if (!open3d::io::ReadPointCloud(path, pcd))
    return Error{std::string(role) + " '" + path + "': not a point cloud Open3D can read"};
  if (pcd.points_.empty())
    return Error{std::string(role) + " '" + path + "': the cloud has no points"};
  for (const auto& p : pcd.points_)
    if (!p.allFinite())
      return Error{std::string(role) + " '" + path + "': holds a non-finite point"};
  return pcd;
}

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
      {"source", true, true, "cloud to align (PLY or any Open3D format)"},
      {"target", true, true, "reference cloud; normals estimated if missing"},
      {"init", true, false, "initial T_target_source: 16 numbers, row-major 4x4"},
      {"max-dist", true, false, "association distance in metres (default 1.0)"},
      {"max-iterations", true, false, "Gauss-Newton iterations at most (default 50)"},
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
  const auto max_dist = args->GetDouble("max-dist", 1.0);
  const auto max_iter = args->GetInt("max-iterations", 50);
  if (!max_dist.ok() || !(*max_dist > 0.0)) {
    fmt::print(stderr, "register: --max-dist must be a positive number\n");
    return 2;
  }
  if (!max_iter.ok() || *max_iter < 1 || *max_iter > 10000) {
    fmt::print(stderr, "register: --max-iterations must be an integer in [1, 10000]\n");
    return 2;
  }
  geometry::SE3 init;
  if (const auto path = args->Get("init")) {
    auto T = ReadInit(*path);
    if (!T.ok()) {
      fmt::print(stderr, "register: {}\n", T.error().message);
      return 2;
    }
    init = *T;
  }

  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  auto source = ReadCloud(*args->Get("source"), "--source");
  if (!source.ok()) {
    fmt::print(stderr, "register: {}\n", source.error().message);
    return 1;
  }
  auto target = ReadCloud(*args->Get("target"), "--target");
  if (!target.ok()) {
    fmt::print(stderr, "register: {}\n", target.error().message);
    return 1;
  }
  if (!target->HasNormals()) {
    target->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(*max_dist, 30));
  }

  cloud::VoxelHashMap map({*max_dist, 64, *max_dist / 10.0});
  map.Reserve(target->points_.size() / 8 + 16);
  for (size_t i = 0; i < target->points_.size(); ++i) {
    cloud::MapPoint p;
    p.position = target->points_[i].cast<float>();
    const Eigen::Vector3d n = target->normals_[i];
    p.normal = (n.norm() > 0 ? n.normalized() : n).cast<float>();
    map.Add(p);
  }

  estimation::IcpConfig cfg;
  cfg.max_iterations = static_cast<int>(*max_iter);
  cfg.gates = {*max_dist, *max_dist};
  cfg.convergence = {1e-5, 1e-4, 3};
  auto result = estimation::RunIcp(cfg, source->points_, map, init);
  if (!result.ok()) {
    fmt::print(stderr, "register: {}\n", result.error().message);
    return 1;
  }
  const Eigen::Matrix4d T = result->T_ts.Matrix();
  for (int r = 0; r < 4; ++r)
    fmt::print("{:.9f} {:.9f} {:.9f} {:.9f}\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
  fmt::print(stderr,
             "register: {} iterations{}, {} of {} source points matched ({:.1f}%), "
             "rmse {:.4f} m\n",
             result->iterations, result->converged ? " (converged)" : " (not converged)",
             result->num_matched, result->num_points, 100.0 * result->matched_fraction,
             result->rmse_m);
  return 0;
}

}  // namespace whiteout::apps
