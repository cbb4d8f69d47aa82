// whiteout export map --map DIR --out FILE.ply
// whiteout export scan --sequence DIR --sensor lidar|radar --index N --out FILE.ply
// whiteout export trajectory --pred FILE.txt --out FILE.ply
// Clouds and paths as PLY through Open3D's writer, so that they open in CloudCompare,
// Open3D or MeshLab: a map is every teach submap placed in the first vertex's frame (by
// the compounded odometry edges); a scan is a lidar sweep as recorded or a radar scan's
// CFAR targets, in the sensor frame; a trajectory is the positions of inv(T_vi) of an
// odometry prediction file joined by line segments.
#include <fmt/core.h>
#include <open3d/geometry/LineSet.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/LineSetIO.h>
#include <open3d/io/PointCloudIO.h>

#include <filesystem>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "core/map/map_io.h"
#include "eval/odometry_file.h"
#include "eval/report/teach_vertex_poses.h"
#include "sensors/radar/radar_detect.h"
#include "sensors/sequence/open_sequence.h"

namespace whiteout::apps {
namespace {

namespace fs = std::filesystem;

int Fail(const std::string& message) {
  fmt::print(stderr, "export: {}\n", message);
  return 1;
}

// Open3D writes in place; write beside the target and rename so that a failed export
// never leaves a half-written file under the requested name.
template <typename Write>
int WriteAtomically(const fs::path& out, Write write, size_t count, const char* what) {
  fs::path tmp = out;
  tmp += ".tmp.ply";
  if (!write(tmp.string())) return Fail(out.string() + ": Open3D could not write the file");
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) return Fail(out.string() + ": " + ec.message());
  fmt::print("wrote {} ({} {})\n", out.string(), count, what);
  return 0;
}

int ExportMap(const CliArgs& args) {
  auto graph = map::LoadMap(*args.Get("map"));
  if (!graph.ok()) return Fail(graph.error().message);
  auto placed = eval::report::TeachVertexPoses(*graph);
  if (!placed.ok()) return Fail(*args.Get("map") + ": " + placed.error().message);
  open3d::geometry::PointCloud pcd;
  for (const auto& v : *placed) {
    for (const auto& p : graph->vertex(v.id).submap.points) {
      pcd.points_.push_back(v.T_v0_v * p.position.cast<double>());
      pcd.normals_.push_back(v.T_v0_v.Rotation().Matrix() * p.normal.cast<double>());
      const double g = std::clamp(static_cast<double>(p.intensity), 0.0, 1.0);
      pcd.colors_.emplace_back(g, g, g);
    }
  }
  if (pcd.points_.empty()) return Fail(*args.Get("map") + ": the map's submaps have no points");
  const fs::path out = *args.Get("out");
  return WriteAtomically(
      out, [&](const std::string& f) { return open3d::io::WritePointCloud(f, pcd); },
      pcd.points_.size(), "points");
}

int ExportScan(const CliArgs& args) {
  const std::string sensor = args.GetOr("sensor", "");
  if (sensor != "lidar" && sensor != "radar") return Fail("--sensor must be lidar or radar");
  auto index = args.GetInt("index", 0);
  if (!index.ok()) return Fail(index.error().message);
  auto seq = sensors::OpenSequence(*args.Get("sequence"));
  if (!seq.ok()) return Fail(seq.error().message);
  const auto s = sensor == "lidar" ? sensors::Sensor::kLidar : sensors::Sensor::kRadar;
  const size_t frames = (*seq)->FrameTimes(s).size();
  if (*index < 0 || static_cast<size_t>(*index) >= frames)
    return Fail(fmt::format("--index {}: the sequence has {} {} frames", *index, frames, sensor));
  open3d::geometry::PointCloud pcd;
  if (s == sensors::Sensor::kLidar) {
    auto scan = (*seq)->Lidar(static_cast<size_t>(*index));
    if (!scan.ok()) return Fail(scan.error().message);
    for (const auto& p : scan->points) pcd.points_.emplace_back(p.x, p.y, p.z);
  } else {
    auto scan = (*seq)->Radar(static_cast<size_t>(*index));
    if (!scan.ok()) return Fail(scan.error().message);
    auto targets = radar::DetectRadarTargets(*scan);
    if (!targets.ok()) return Fail(targets.error().message);
    for (const auto& p : targets->points) pcd.points_.push_back(p.position.cast<double>());
  }
  if (pcd.points_.empty()) return Fail("the scan has no points");
  return WriteAtomically(
      *args.Get("out"), [&](const std::string& f) { return open3d::io::WritePointCloud(f, pcd); },
      pcd.points_.size(), "points");
}

int ExportTrajectory(const CliArgs& args) {
  auto poses = eval::ReadOdometryFile(*args.Get("pred"));
  if (!poses.ok()) return Fail(poses.error().message);
  open3d::geometry::LineSet lines;
  for (const auto& p : *poses) lines.points_.push_back(p.T_vi.Inverse().Translation());
  for (size_t i = 1; i < lines.points_.size(); ++i)
    lines.lines_.emplace_back(static_cast<int>(i - 1), static_cast<int>(i));
  return WriteAtomically(
      *args.Get("out"), [&](const std::string& f) { return open3d::io::WriteLineSet(f, lines); },
      lines.points_.size(), "poses");
}

}  // namespace

int RunExportCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"out", true, true, "PLY file to write"},
      {"map", true, false, "map: map directory written by `whiteout teach`"},
      {"sequence", true, false, "scan: a sequence folder (Boreas, RADIATE, Oxford, MulRan)"},
      {"sensor", true, false, "scan: lidar | radar"},
      {"index", true, false, "scan: frame index (default 0)"},
      {"pred", true, false, "trajectory: odometry prediction file (<sequence>.txt)"},
  };
  const std::string what = argc > 1 ? argv[1] : "";
  if (what != "map" && what != "scan" && what != "trajectory") {
    fmt::print(stderr, "export: say what to export: map, scan or trajectory\n{}",
               CliArgs::Usage("export map|scan|trajectory", specs));
    return 2;
  }
  auto args = CliArgs::Parse(argc - 1, argv + 1, specs);
  if (!args.ok()) {
    fmt::print(stderr, "{}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("export " + what, specs));
    return 0;
  }
  const char* need = what == "map" ? "map" : what == "scan" ? "sequence" : "pred";
  if (!args->Has(need)) {
    fmt::print(stderr, "export {}: --{} is required\n", what, need);
    return 2;
  }
  if (what == "map") return ExportMap(*args);
  if (what == "scan") return ExportScan(*args);
  return ExportTrajectory(*args);
}

}  // namespace whiteout::apps
