// `whiteout report` in a real browser: a results folder in the demo's layout is built from
// the real ground truth of the 2021-08-05 (teach) and 2021-09-02 (repeat) drives, 30 s of
// each (odometry predictions with drift, localization estimates with noise and gaps, a
// taught lidar map with submaps, one live lidar scan, a config file), written through the
// project's own writers; the page is rendered by headless Chromium (Debian's package,
// installed by `./whiteout setup`). The test fails on any script error or a plot without
// data points, and saves a screenshot to the test's outputs. A second folder with missing
// and corrupt files must still render, marking those parts missing with the reason.
#include <doctest/doctest.h>
#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>

#include "core/base/atomic_file.h"
#include "core/map/map_io.h"
#include "eval/localization_file.h"
#include "eval/odometry_file.h"
#include "eval/report/headless_chromium.h"
#include "eval/report/report_page.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

namespace whiteout {
namespace {

namespace fs = std::filesystem;
using geometry::SE3;
using testing::Contains;
using testing::SharedDataPath;

constexpr char kTeach[] = "boreas-2021-08-05-13-34";
constexpr char kRepeat[] = "boreas-2021-09-02-11-42";
constexpr size_t kFrames = 300;  // 30 s of lidar at 10 Hz

std::vector<boreas::PoseRecord> ReadPoses(const std::string& seq, const std::string& file) {
  auto poses = boreas::ReadPoseCsv(SharedDataPath("boreas-gt/" + seq + "/applanix/" + file));
  REQUIRE_MESSAGE(poses.ok(), poses.error().message);
  return *poses;
}

// The window of `poses` starting nearest to `start` (by position).
std::vector<boreas::PoseRecord> WindowNear(const std::vector<boreas::PoseRecord>& poses,
                                           const Eigen::Vector3d& start) {
  size_t best = 0;
  for (size_t i = 0; i + kFrames < poses.size(); ++i)
    if ((poses[i].T_enu_sensor.Translation() - start).norm() <
        (poses[best].T_enu_sensor.Translation() - start).norm())
      best = i;
  return {poses.begin() + best, poses.begin() + best + kFrames};
}

// Ground-truth-only Boreas folder: applanix lidar and radar poses, calibration.
void WriteSequence(const fs::path& root, const std::string& seq,
                   const std::vector<boreas::PoseRecord>& lidar) {
  const fs::path dir = root / seq;
  fs::create_directories(dir / "applanix");
  REQUIRE(boreas::WritePoseCsv(lidar, dir / "applanix" / "lidar_poses.csv").ok());
  std::vector<boreas::PoseRecord> radar;
  for (size_t i = 0; i < lidar.size(); i += 2) radar.push_back(lidar[i]);  // ~4 Hz stand-in
  REQUIRE(boreas::WritePoseCsv(radar, dir / "applanix" / "radar_poses.csv").ok());
  fs::create_directories(dir / "calib");
  fs::copy_file(SharedDataPath("boreas-gt/" + seq + "/calib/T_applanix_lidar.txt"),
                dir / "calib" / "T_applanix_lidar.txt");
}

SE3 Perturb(std::mt19937& rng, double sigma_m, double sigma_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  geometry::Vector6d xi;
  xi << sigma_m * n(rng), sigma_m * n(rng), 0.2 * sigma_m * n(rng), 0.2 * sigma_rad * n(rng),
      0.2 * sigma_rad * n(rng), sigma_rad * n(rng);
  return SE3::Exp(xi);
}

struct Folder {
  fs::path root;
  int64_t scan_stamp_us = 0;
};

Folder BuildResultsFolder(const std::string& name) {
  Folder f{testing::FreshTestDir(name)};
  const fs::path sim = f.root / "sim";
  std::mt19937 rng(7);
  const auto all_teach = ReadPoses(kTeach, "lidar_poses.csv");
  const auto teach = WindowNear(all_teach, all_teach[all_teach.size() / 3].T_enu_sensor.Translation());
  const auto repeat = WindowNear(ReadPoses(kRepeat, "lidar_poses.csv"),
                                 teach.front().T_enu_sensor.Translation());
  WriteSequence(sim, kTeach, teach);
  WriteSequence(sim, kRepeat, repeat);

  // Odometry: ground truth T_vi = inv(T_enu_lidar) with a growing heading drift.
  fs::create_directories(f.root / "pred" / "lidar");
  // Ground truth T_vi = T_applanix_lidar inv(T_enu_lidar) (eval/odometry_ground_truth.h),
  // with a slowly growing drift.
  auto calib = boreas::ReadCalibration(sim / kTeach);
  REQUIRE_MESSAGE(calib.ok(), calib.error().message);
  std::vector<eval::StampedPose> pred;
  SE3 drift;
  for (size_t i = 0; i < teach.size(); ++i) {
    if (i > 0) drift = drift * Perturb(rng, 0.002, 0.0001);
    pred.push_back({teach[i].t_us, drift * calib->T_applanix_lidar * teach[i].T_enu_sensor.Inverse()});
  }
  REQUIRE(eval::WriteOdometryFile(f.root / "pred/lidar" / (std::string(kTeach) + ".txt"), pred).ok());
  REQUIRE(WriteFileAtomically(f.root / "pred/lidar" / (std::string(kTeach) + ".log"),
                              "300 lidar frames, 0 not registered; preprocessing 40.0 ms, CT-ICP "
                              "60.5 ms, map 5.0 ms a frame\n")
              .ok());
  REQUIRE(WriteFileAtomically(f.root / "pred/lidar" / (std::string(kTeach) + ".config.yaml"),
                              "sensor: lidar\nct_icp:\n  max_iterations: 15\n")
              .ok());

  // Map: a vertex every 10 frames, each with a submap of a wall beside the road.
  map::PoseGraph graph;
  graph.SetSensor({"lidar", SE3()});
  std::vector<size_t> vertex_frames;
  for (size_t i = 0; i < teach.size(); i += 10) {
    cloud::PointCloud submap;
    submap.stamp_us = teach[i].t_us;  // points taken at the vertex's own time
    for (int k = 0; k < 400; ++k) {
      cloud::CloudPoint p;
      p.position = Eigen::Vector3f(-20.0f + 0.1f * k, (k % 2 ? 8.0f : -8.0f), 0.5f);
      p.normal = Eigen::Vector3f(0, k % 2 ? -1.0f : 1.0f, 0);
      p.intensity = 0.5f;
      submap.points.push_back(p);
    }
    const map::VertexId id = graph.AddVertex(map::kTeachRun, teach[i].t_us, submap);
    if (!vertex_frames.empty()) {
      const SE3 T_to_from =
          teach[i].T_enu_sensor.Inverse() * teach[vertex_frames.back()].T_enu_sensor;
      REQUIRE(graph.AddEdge({id - 1, id, map::EdgeKind::kTemporal, T_to_from,
                             1e-4 * geometry::Matrix6d::Identity()})
                  .ok());
    }
    vertex_frames.push_back(i);
  }
  const Status saved = map::SaveMap(graph, f.root / "maps" / "lidar");
  REQUIRE_MESSAGE(saved.ok(), saved.error().message);

  // Localization: each repeat frame against the nearest vertex, with noise; frames 100..129
  // are lost (no estimate), as a drive through a blockage would be.
  std::vector<eval::LocalizationEstimate> estimates;
  for (size_t j = 0; j < repeat.size(); ++j) {
    if (j >= 100 && j < 130) continue;
    size_t best = vertex_frames.front();
    for (size_t v : vertex_frames)
      if ((teach[v].T_enu_sensor.Translation() - repeat[j].T_enu_sensor.Translation()).norm() <
          (teach[best].T_enu_sensor.Translation() - repeat[j].T_enu_sensor.Translation()).norm())
        best = v;
    const SE3 T_gt = teach[best].T_enu_sensor.Inverse() * repeat[j].T_enu_sensor;
    estimates.push_back({repeat[j].t_us, teach[best].t_us, Perturb(rng, 0.05, 0.002) * T_gt, {}});
  }
  fs::create_directories(f.root / "loc" / "lidar-to-lidar");
  REQUIRE(eval::WriteLocalizationFile(
              f.root / "loc/lidar-to-lidar" / (std::string(kRepeat) + ".txt"), estimates)
              .ok());
  REQUIRE(WriteFileAtomically(f.root / "loc/lidar-to-lidar" / (std::string(kRepeat) + ".log"),
                              "lidar-to-lidar: 270 of 300 frames localized (150.0 ms a frame)\n")
              .ok());

  // The live lidar scan the report places on its submap: the middle estimate's frame.
  f.scan_stamp_us = estimates[estimates.size() / 2].t_test_us;
  boreas::LidarScan scan;
  scan.stamp_us = f.scan_stamp_us;
  // Two walls, the points timed across the 0.1 s sweep as a spinning lidar takes them.
  for (int k = 0; k < 300; ++k)
    scan.points.push_back({-15.0f + 0.1f * k, k % 2 ? 8.0f : -8.0f, 0.5f, 10.0f, 0.0f,
                           -0.05f + 0.1f * static_cast<float>(k) / 299.0f});
  REQUIRE(boreas::WriteLidarBin(scan, sim / kRepeat / "lidar").ok());
  return f;
}

struct Rendered {
  std::string result_json;
  double page_mb = 0;
  double chromium_s = 0;
};

Rendered Render(const Folder& f, const std::string& name) {
  eval::report::ResultsFolder folder{f.root, f.root / "sim"};
  const fs::path page = f.root / (name + ".html");
  REQUIRE_MESSAGE(eval::report::WriteReport(folder, page).ok(), "writing " << page);
  const auto chromium = eval::report::FindChromium();
  REQUIRE_MESSAGE(chromium.has_value(), "no /usr/bin/chromium: run ./whiteout setup");
  eval::report::ChromiumOptions options;
  options.chromium = *chromium;
  options.profile_dir = fs::path(std::getenv("TEST_TMPDIR")) / ("chromium-" + name);
  const auto t0 = std::chrono::steady_clock::now();
  auto dom = eval::report::DumpDom(page, "", options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE_MESSAGE(dom.ok(), dom.error().message);
  auto result = eval::report::ElementText(*dom, "render-result");
  REQUIRE_MESSAGE(result.ok(), result.error().message);
  if (const char* outputs = std::getenv("TEST_UNDECLARED_OUTPUTS_DIR")) {
    eval::report::ChromiumOptions tall = options;
    tall.height = 5200;  // the whole page
    const Status shot = eval::report::Screenshot(page, fs::path(outputs) / (name + ".png"), tall);
    CHECK_MESSAGE(shot.ok(), (shot.ok() ? "" : shot.error().message));
    fs::copy_file(page, fs::path(outputs) / (name + ".html"), fs::copy_options::overwrite_existing);
  }
  return {*result, fs::file_size(page) * 1e-6, seconds};
}

// {"name":..,"points":N} of every plot the page drew.
std::vector<std::pair<std::string, long>> Plots(const std::string& json) {
  std::vector<std::pair<std::string, long>> out;
  static const std::regex re(R"re(\{"name":"([^"]+)","points":([0-9]+)\})re");
  for (std::sregex_iterator it(json.begin(), json.end(), re), end; it != end; ++it)
    out.emplace_back((*it)[1], std::stol((*it)[2]));
  return out;
}

double RenderMs(const std::string& json) {
  std::smatch m;
  static const std::regex re(R"("render_ms":([0-9.]+))");
  return std::regex_search(json, m, re) ? std::stod(m[1]) : -1.0;
}

TEST_CASE("the report renders in headless Chromium without script errors, every plot with data") {
  const Folder f = BuildResultsFolder("results");
  const Rendered r = Render(f, "report");
  INFO(r.result_json.substr(0, 2000));
  CHECK(Contains(r.result_json, "\"errors\":[]"));
  const auto plots = Plots(r.result_json);
  // Lidar trajectory and drift, three error curves and two histograms, the map, the scan.
  CHECK(plots.size() == 9);
  for (const auto& [name, points] : plots) {
    INFO(name);
    CHECK(points > 0);
  }
  const auto has = [&](const std::string& name) {
    return std::any_of(plots.begin(), plots.end(), [&](const auto& p) { return p.first == name; });
  };
  CHECK(has("map-lidar"));
  CHECK(has("scan-on-submap"));
  CHECK(has("drift-lidar"));
  // What this folder lacks is marked, not dropped: no radar odometry, no radar map.
  CHECK(Contains(r.result_json, "radar odometry:"));
  CHECK(Contains(r.result_json, "radar map:"));
  CHECK(r.page_mb < 5.0);
  // Reported, not asserted (BENCHMARKS.md).
  fmt::print("report page {:.2f} MB; drawn in {:.0f} ms in the page; chromium --dump-dom "
             "{:.2f} s wall\n",
             r.page_mb, RenderMs(r.result_json), r.chromium_s);
}

TEST_CASE("missing and corrupt inputs are marked missing with the reason, the rest still renders") {
  const Folder f = BuildResultsFolder("broken");
  // A localization file with a truncated line, a graph.txt cut short, no odometry log.
  {
    std::ofstream loc(f.root / "loc/lidar-to-lidar" / (std::string(kRepeat) + ".txt"),
                      std::ios::app);
    loc << "1630000000 12 0.5\n";
  }
  { std::ofstream graph(f.root / "maps/lidar/graph.txt", std::ios::trunc); graph << "whiteout_map 1\nvertices 3\n"; }
  fs::remove(f.root / "pred/lidar" / (std::string(kTeach) + ".log"));
  fs::create_directories(f.root / "loc" / "sideways");
  const Rendered r = Render(f, "broken");
  INFO(r.result_json.substr(0, 3000));
  CHECK(Contains(r.result_json, "\"errors\":[]"));
  CHECK(Contains(r.result_json, "lidar-to-lidar localization: "));
  CHECK(Contains(r.result_json, std::string(kRepeat) + ".txt"));  // names the corrupt file
  CHECK(Contains(r.result_json, "lidar map: "));
  CHECK(Contains(r.result_json, "graph.txt"));
  CHECK(Contains(r.result_json, "lidar odometry frame rate: "));
  CHECK(Contains(r.result_json, "sideways localization: "));
  // The odometry, whose files are intact, still draws.
  const auto plots = Plots(r.result_json);
  CHECK(plots.size() == 2);
  for (const auto& [name, points] : plots) CHECK(points > 0);
}

TEST_CASE("a results folder that does not exist gives a page that says so") {
  const fs::path nowhere = testing::FreshTestDir("empty") / "nowhere";
  eval::report::ResultsFolder folder{nowhere, nowhere / "sim"};
  const std::string data = eval::report::ReportDataJson(folder);
  CHECK(Contains(data, "no such folder"));
  CHECK(Contains(data, "odometry predictions"));  // "<" is escaped in the data block
  CHECK(Contains(eval::report::ReportHtml(data), "id=\"report-data\""));
}

}  // namespace
}  // namespace whiteout
