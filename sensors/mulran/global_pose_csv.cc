#include "sensors/mulran/global_pose_csv.h"

#include <algorithm>
#include <Eigen/LU>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

namespace whiteout::mulran {

namespace {

bool ParseDouble(std::string_view s, double* out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(*out);
}

bool ParseInt(std::string_view s, int64_t* out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

Result<std::vector<GlobalPose>> ReadGlobalPoseCsv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) return Error{file + ": cannot open"};
  std::vector<GlobalPose> poses;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file + ":" + std::to_string(line_no);
    std::vector<std::string_view> fields;
    std::string_view rest(line);
    for (size_t comma; (comma = rest.find(',')) != std::string_view::npos; rest.remove_prefix(comma + 1))
      fields.push_back(rest.substr(0, comma));
    fields.push_back(rest);
    if (fields.size() != 13) {
      return Error{where + ": expected 13 comma-separated fields (stamp_ns and a 3x4 [R|t]), got " +
                   std::to_string(fields.size())};
    }
    GlobalPose p;
    if (!ParseInt(fields[0], &p.t_ns)) return Error{where + ": the stamp is not an integer (ns)"};
    Eigen::Matrix<double, 3, 4> m;
    for (int k = 0; k < 12; ++k) {
      if (!ParseDouble(fields[k + 1], &m(k / 4, k % 4)))
        return Error{where + ": field " + std::to_string(k + 2) + " is not a finite number"};
    }
    const Eigen::Matrix3d R = m.leftCols<3>();
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-3 || R.determinant() < 0) {
      return Error{where + ": the 3x3 part is not a rotation (|R^T R - I| = " + std::to_string(err) + ")"};
    }
    if (!poses.empty() && p.t_ns <= poses.back().t_ns)
      return Error{where + ": stamps must increase (" + std::to_string(p.t_ns) + " after " +
                   std::to_string(poses.back().t_ns) + ")"};
    p.T_world_base = geometry::SE3(geometry::SO3::FromMatrix(R), m.col(3));
    poses.push_back(p);
  }
  if (poses.empty()) return Error{file + ": no poses"};
  return poses;
}

std::optional<geometry::SE3> InterpolateGlobalPose(std::span<const GlobalPose> poses, int64_t t_ns,
                                                   int64_t max_gap_ns) {
  if (poses.empty() || t_ns < poses.front().t_ns || t_ns > poses.back().t_ns) return std::nullopt;
  auto it = std::lower_bound(poses.begin(), poses.end(), t_ns,
                             [](const GlobalPose& p, int64_t t) { return p.t_ns < t; });
  if (it->t_ns == t_ns) return it->T_world_base;
  const GlobalPose& b = *it;
  const GlobalPose& a = *(it - 1);
  if (b.t_ns - a.t_ns > max_gap_ns) return std::nullopt;
  const double alpha = double(t_ns - a.t_ns) / double(b.t_ns - a.t_ns);
  const geometry::SE3 d = a.T_world_base.Inverse() * b.T_world_base;
  return a.T_world_base * geometry::SE3::Exp(alpha * d.Log());
}

}  // namespace whiteout::mulran
