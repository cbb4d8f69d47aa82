#include "eval/localization_file.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace whiteout::eval {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const char* d = std::getenv("TEST_TMPDIR");
  return d ? fs::path(d) : fs::temp_directory_path();
}

fs::path WriteText(const std::string& name, const std::string& text) {
  const auto path = TempDir() / name;
  std::ofstream(path) << text;
  return path;
}

std::vector<LocalizationEstimate> Estimates(bool with_info) {
  std::vector<LocalizationEstimate> v;
  for (int k = 0; k < 3; ++k) {
    LocalizationEstimate e;
    e.t_test_us = 1630597331058472 + 100000 * k;
    e.t_ref_us = 1628184886518266 + 103000 * k;
    e.T_s1_s2 = geometry::SE3::Exp(
        (geometry::Vector6d() << 0.3 * k, -0.1, 0.02, 0.001 * k, -0.002, 0.01 * k).finished());
    if (with_info) {
      geometry::Matrix6d info = geometry::Matrix6d::Identity() * (1000.0 + k);
      info(0, 1) = info(1, 0) = 12.5;
      e.information = info;
    }
    v.push_back(e);
  }
  return v;
}

TEST_CASE("localization files round-trip with and without inverse covariances") {
  for (const bool with_info : {false, true}) {
    const auto est = Estimates(with_info);
    const auto path = TempDir() / (with_info ? "loc_info.txt" : "loc.txt");
    REQUIRE(WriteLocalizationFile(path, est).ok());
    const auto read = ReadLocalizationFile(path);
    REQUIRE_MESSAGE(read.ok(), read.error().message);
    REQUIRE(read->size() == est.size());
    for (size_t k = 0; k < est.size(); ++k) {
      CHECK((*read)[k].t_test_us == est[k].t_test_us);
      CHECK((*read)[k].t_ref_us == est[k].t_ref_us);
      CHECK(((*read)[k].T_s1_s2.Matrix() - est[k].T_s1_s2.Matrix()).cwiseAbs().maxCoeff() < 1e-15);
      REQUIRE((*read)[k].information.has_value() == with_info);
      if (with_info) CHECK(*(*read)[k].information == *est[k].information);
    }
  }
}

void CheckError(const std::string& name, const std::string& text, const std::string& expected) {
  const auto path = WriteText(name, text);
  const auto read = ReadLocalizationFile(path);
  REQUIRE_FALSE(read.ok());
  INFO(read.error().message);
  CHECK(read.error().message.find(path.string()) == 0);
  CHECK(read.error().message.find(expected) != std::string::npos);
}

TEST_CASE("a zero, indefinite or asymmetric inverse covariance or a 1e300 translation is refused") {
  const std::string head = "1630597331058472 1628184886518266 1 0 0 0 0 1 0 0 0 0 1 0";
  auto line_with = [&](const geometry::Matrix6d& info) {
    std::string s = head;
    for (int k = 0; k < 36; ++k) s += " " + std::to_string(info(k / 6, k % 6));
    return s + "\n";
  };
  auto error_of = [](const char* name, const std::string& text) {
    const auto r = ReadLocalizationFile(WriteText(name, text));
    REQUIRE_FALSE(r.ok());
    return r.error().message;
  };
  CHECK(error_of("zero.txt", line_with(geometry::Matrix6d::Zero()))
            .find("zero.txt:1: the 6x6 inverse covariance is zero") != std::string::npos);
  CHECK(error_of("negative.txt", line_with(-geometry::Matrix6d::Identity()))
            .find("negative.txt:1: the 6x6 inverse covariance is not positive definite") !=
        std::string::npos);
  geometry::Matrix6d asym = geometry::Matrix6d::Identity();
  asym(0, 1) = 0.5;
  CHECK(error_of("asym.txt", line_with(asym)).find("asym.txt:1: the 6x6 inverse covariance is "
                                                   "not symmetric") != std::string::npos);
  CHECK(error_of("far.txt", "1630597331058472 1628184886518266 1 0 0 1e300 0 1 0 0 0 0 1 0\n")
            .find("far.txt:1: a translation component is 1e+300 m") != std::string::npos);
  CHECK(ReadLocalizationFile(WriteText("pd.txt", line_with(geometry::Matrix6d::Identity()))).ok());
}

TEST_CASE("malformed localization files give errors naming file and line") {
  const std::string pose = " 1 0 0 0 0 1 0 0 0 0 1 0";
  std::string info;
  for (int k = 0; k < 36; ++k) info += k % 7 == 0 ? " 1" : " 0";
  CheckError("l_fields.txt", "10 5" + pose + " 7\n", ":1: expected 14 fields");
  CheckError("l_time.txt", "10 5.5" + pose + "\n", ":1: t_test and t_ref must be integer");
  CheckError("l_num.txt", "10 5 1 0 0 0 0 1 0 0 0 0 1 zero\n", ":1: field 14 ('zero')");
  CheckError("l_order.txt", "10 5" + pose + "\n10 6" + pose + "\n",
             ":2: t_test 10 is not after the previous line's 10");
  CheckError("l_mixed.txt", "10 5" + pose + info + "\n20 6" + pose + "\n",
             ":2: some lines carry a 6x6 inverse covariance and others do not");
  CheckError("l_rot.txt", "10 5 1 1 0 0 0 1 0 0 0 0 1 0\n", ":1: the 3x3 block is not a rotation");
  CheckError("l_empty.txt", "", "no estimates in localization file");
  const auto ok = ReadLocalizationFile(WriteText("l_ok.txt", "10 5" + pose + info + "\n"));
  REQUIRE(ok.ok());
  CHECK((*ok)[0].information->trace() == 6.0);
}

}  // namespace
}  // namespace whiteout::eval
