#include "apps/runner/config_yaml.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>

namespace whiteout::runner {
namespace {

struct ExampleConfig {
  double voxel_m = 0.3;
  int max_points = 20000;
  bool use_doppler = true;
  std::string loss = "cauchy";
  Eigen::Matrix<double, 6, 1> qc = Eigen::Matrix<double, 6, 1>::Constant(5.0);
};

template <class V>
void BindFields(V& v, ExampleConfig& c) {
  v("voxel_m", c.voxel_m);
  v("max_points", c.max_points);
  v("use_doppler", c.use_doppler);
  v("loss", c.loss);
  v("qc", c.qc);
}

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const char* t = std::getenv("TEST_TMPDIR");
  const auto path = std::filesystem::path(t ? t : "/tmp") / name;
  std::ofstream(path) << text;
  return path;
}

auto Bind = [](auto& v, ExampleConfig& c) { BindFields(v, c); };

TEST_CASE("a YAML file overrides only the fields it names") {
  auto doc = ConfigDocument::Load(
      WriteTemp("ok.yaml", "example:\n  voxel_m: 0.5\n  qc: [1, 2, 3, 4, 5, 6]\n"));
  REQUIRE(doc.ok());
  ExampleConfig c;
  doc->Read("example", c, Bind);
  REQUIRE(doc->Finish().ok());
  CHECK(c.voxel_m == 0.5);
  CHECK(c.max_points == 20000);
  CHECK(c.qc[5] == 6.0);
}

TEST_CASE("typos, wrong types and unknown sections are errors naming the file and key") {
  auto doc = ConfigDocument::Load(WriteTemp(
      "bad.yaml", "example:\n  voxle_m: 0.5\n  max_points: many\n  qc: [1, 2]\nother: {}\n"));
  REQUIRE(doc.ok());
  ExampleConfig c;
  doc->Read("example", c, Bind);
  const Status s = doc->Finish();
  REQUIRE_FALSE(s.ok());
  const std::string& m = s.error().message;
  CHECK(m.find("bad.yaml") != std::string::npos);
  CHECK(m.find("voxle_m: unknown key") != std::string::npos);
  CHECK(m.find("max_points: cannot read 'many' as an integer") != std::string::npos);
  CHECK(m.find("qc: cannot read") != std::string::npos);
  CHECK(m.find("unknown section 'other'") != std::string::npos);
  CHECK(c.max_points == 20000);
}

TEST_CASE("malformed YAML and a missing file are clear errors") {
  auto bad = ConfigDocument::Load(WriteTemp("broken.yaml", "example: [1, 2\n"));
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("broken.yaml: not valid YAML") != std::string::npos);
  auto missing = ConfigDocument::Load("/nonexistent/x.yaml");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("no such config file") != std::string::npos);
}

TEST_CASE("a folder given as the config file is an error, not a crash") {
  const char* t = std::getenv("TEST_TMPDIR");
  const auto dir = std::filesystem::path(t ? t : "/tmp") / "a_folder.yaml";
  std::filesystem::create_directories(dir);
  auto doc = ConfigDocument::Load(dir);
  REQUIRE_FALSE(doc.ok());
  CHECK(doc.error().message.find("a_folder.yaml: is a folder") != std::string::npos);
}

TEST_CASE("a key given twice is an error naming the file, the key and both lines") {
  auto doc = ConfigDocument::Load(
      WriteTemp("twice.yaml", "example:\n  voxel_m: 0.5\n  max_points: 3\n  voxel_m: 0.9\n"));
  REQUIRE_FALSE(doc.ok());
  const std::string& m = doc.error().message;
  CHECK(m.find("twice.yaml:4: key 'example.voxel_m' appears twice (first on line 2)") !=
        std::string::npos);
  auto sections = ConfigDocument::Load(WriteTemp("twice2.yaml", "example: {}\nexample: {}\n"));
  REQUIRE_FALSE(sections.ok());
  CHECK(sections.error().message.find("key 'example' appears twice") != std::string::npos);
}

TEST_CASE("a key that is not a plain name is an error, not an exception") {
  auto doc = ConfigDocument::Load(WriteTemp("complex.yaml", "? [a, b]\n: 1\n"));
  REQUIRE_FALSE(doc.ok());
  CHECK(doc.error().message.find("complex.yaml:1: a key under '(top level)' is not a plain name") !=
        std::string::npos);
}

TEST_CASE("the effective configuration reads back to the same values") {
  ExampleConfig c;
  c.voxel_m = 0.25;
  c.loss = "huber";
  EffectiveConfig eff;
  eff.Add("example", c, Bind);
  const auto path = WriteTemp("unused", "");
  const auto out = path.parent_path() / "effective.yaml";
  REQUIRE(eff.Write(out).ok());
  auto doc = ConfigDocument::Load(out);
  REQUIRE(doc.ok());
  ExampleConfig back;
  doc->Read("example", back, Bind);
  REQUIRE(doc->Finish().ok());
  CHECK(back.voxel_m == 0.25);
  CHECK(back.loss == "huber");
  CHECK(back.qc == c.qc);
}

}  // namespace
}  // namespace whiteout::runner
