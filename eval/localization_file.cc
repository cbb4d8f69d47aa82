#include "eval/localization_file.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <fstream>
#include <iterator>
#include <string>

#include "core/base/atomic_file.h"
#include "eval/internal/text_fields.h"

namespace whiteout::eval {
namespace {

// A live frame sits metres from its map vertex; 1e6 m is beyond any drive, and squaring a
// translation near 1e300 in the metrics overflows to inf.
constexpr double kMaxTranslationM = 1e6;

// Empty when `info` is a usable inverse covariance: symmetric and positive definite
// (a zero or indefinite one makes the consistency score meaningless).
std::string InformationProblem(const geometry::Matrix6d& info) {
  const double scale = info.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return "the 6x6 inverse covariance is zero";
  const double asym = (info - info.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-6 * scale) {
    return fmt::format("the 6x6 inverse covariance is not symmetric (max |A - A^T| = {:.3g})",
                       asym);
  }
  Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eig(0.5 * (info + info.transpose()),
                                                        Eigen::EigenvaluesOnly);
  const double smallest = eig.eigenvalues()(0);
  if (eig.info() != Eigen::Success || !(smallest > 0.0)) {
    return fmt::format("the 6x6 inverse covariance is not positive definite (smallest "
                       "eigenvalue {:.3g})",
                       smallest);
  }
  return {};
}

}  // namespace

Result<std::vector<LocalizationEstimate>> ReadLocalizationFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open localization file"};
  std::vector<LocalizationEstimate> out;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto f = internal::SplitFields(line);
    if (f.empty()) continue;
    const std::string where = fmt::format("{}:{}: ", path.string(), line_no);
    if (f.size() != 14 && f.size() != 50) {
      return Error{where + fmt::format("expected 14 fields (t_test t_ref and 12 pose values) or "
                                       "50 (and a 6x6 inverse covariance), got {}",
                                       f.size())};
    }
    LocalizationEstimate e;
    const auto t_test = internal::ParseInt64(f[0]);
    const auto t_ref = internal::ParseInt64(f[1]);
    if (!t_test || !t_ref) {
      return Error{where + "t_test and t_ref must be integer microseconds, got '" +
                   std::string(f[0]) + "' '" + std::string(f[1]) + "'"};
    }
    e.t_test_us = *t_test;
    e.t_ref_us = *t_ref;
    std::vector<double> v(f.size() - 2);
    for (size_t k = 2; k < f.size(); ++k) {
      const auto x = internal::ParseFiniteDouble(f[k]);
      if (!x) {
        return Error{where + fmt::format("field {} ('{}') is not a finite number", k + 1, f[k])};
      }
      v[k - 2] = *x;
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int k = 0; k < 12; ++k) m(k / 4, k % 4) = v[static_cast<size_t>(k)];
    const Eigen::Matrix3d C = m.topLeftCorner<3, 3>();
    const double orth = (C.transpose() * C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orth > 1e-2 || C.determinant() <= 0.0) {
      return Error{where + fmt::format("the 3x3 block is not a rotation (|C^T C - I| = {:.3g})",
                                       orth)};
    }
    const double translation_m = m.topRightCorner<3, 1>().cwiseAbs().maxCoeff();
    if (!(translation_m <= kMaxTranslationM)) {
      return Error{where + fmt::format("a translation component is {:.3g} m, beyond the {:.0e} m "
                                       "of any drive",
                                       translation_m, kMaxTranslationM)};
    }
    e.T_s1_s2 = geometry::SE3::FromMatrix(m);
    if (f.size() == 50) {
      geometry::Matrix6d info;
      for (int k = 0; k < 36; ++k) info(k / 6, k % 6) = v[static_cast<size_t>(12 + k)];
      if (const std::string bad = InformationProblem(info); !bad.empty()) return Error{where + bad};
      e.information = info;
    }
    if (!out.empty()) {
      if (e.t_test_us <= out.back().t_test_us) {
        return Error{where + fmt::format("t_test {} is not after the previous line's {}",
                                         e.t_test_us, out.back().t_test_us)};
      }
      if (e.information.has_value() != out.front().information.has_value()) {
        return Error{where + "some lines carry a 6x6 inverse covariance and others do not"};
      }
    }
    out.push_back(std::move(e));
  }
  if (in.bad()) return Error{path.string() + ": read error"};
  if (out.empty()) return Error{path.string() + ": no estimates in localization file"};
  return out;
}

Status WriteLocalizationFile(const std::filesystem::path& path,
                             std::span<const LocalizationEstimate> estimates) {
  std::string text;
  auto it = std::back_inserter(text);
  for (const auto& e : estimates) {
    if (e.information.has_value() != estimates.front().information.has_value()) {
      return Error{path.string() + ": some estimates have an inverse covariance and others not"};
    }
    fmt::format_to(it, "{} {}", e.t_test_us, e.t_ref_us);
    const Eigen::Matrix4d m = e.T_s1_s2.Matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) fmt::format_to(it, " {}", m(r, c));
    if (e.information) {
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) fmt::format_to(it, " {}", (*e.information)(r, c));
    }
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace whiteout::eval
