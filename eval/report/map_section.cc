#include "eval/report/map_section.h"

#include <algorithm>
#include <cmath>

#include "core/map/map_io.h"
#include "core/map/map_storage.h"
#include "eval/localization_file.h"
#include "core/estimation/ct_icp.h"
#include "eval/report/internal/json_writer.h"
#include "eval/report/scan_deskew.h"
#include "eval/report/teach_vertex_poses.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/radar/radar_detect.h"
#include "sensors/sequence/boreas_folder.h"

namespace whiteout::eval::report {
namespace {

namespace fs = std::filesystem;
using geometry::SE3;

// Plot sizes: enough to see structure from above, small enough to keep a page of a 300 m
// run well under 5 MB (the bound).
constexpr size_t kMaxSubmapPoints = 20000;
constexpr size_t kMaxScanPoints = 6000;
constexpr double kSubmapHalfWidthM = 80.0;

Status WriteMap(const ResultsFolder& folder, const std::string& sensor, JsonWriter* w) {
  const fs::path dir = folder.MapDir(sensor);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": no such map folder"};
  auto graph = map::LoadMap(dir);
  if (!graph.ok()) return graph.error();
  auto placed = TeachVertexPoses(*graph);
  if (!placed.ok()) return Error{dir.string() + ": " + placed.error().message};
  auto storage = map::MeasureMapStorage(dir);
  if (!storage.ok()) return storage.error();
  w->Key("num_vertices").Int(static_cast<long long>(graph->num_vertices()));
  w->Key("path_length_m").Number(storage->teach_path_length_m);
  w->Key("mb_per_km").Number(storage->MegabytesPerKm());
  w->Key("vertices").BeginArray();
  for (const auto& v : *placed)
    w->Number(v.T_v0_v.Translation().x(), 5).Number(v.T_v0_v.Translation().y(), 5);
  w->EndArray();
  // The teach drive's ground truth in the first vertex's frame (vertex frames are robot
  // frames: T_enu_robot = T_enu_sensor inv(T_robot_sensor)).
  const map::Vertex& v0 = graph->vertex(placed->front().id);
  const std::string gt_sensor = graph->sensor() ? graph->sensor()->name : sensor;
  auto seq = FindSequenceWithStamp(folder.gt_root, gt_sensor, v0.timestamp_us);
  if (!seq.ok()) {
    w->Key("route_missing").String(seq.error().message);
    return Ok{};
  }
  auto poses = boreas::ReadPoseCsv(folder.gt_root / *seq / "applanix" / (gt_sensor + "_poses.csv"));
  if (!poses.ok()) return poses.error();
  const SE3 T_robot_sensor = graph->sensor() ? graph->sensor()->T_robot_sensor : SE3();
  SE3 T_v0_enu;
  for (const auto& p : *poses)
    if (p.t_us == v0.timestamp_us) T_v0_enu = (p.T_enu_sensor * T_robot_sensor.Inverse()).Inverse();
  const int64_t last_us = graph->vertex(placed->back().id).timestamp_us;
  w->Key("route_sequence").String(*seq);
  w->Key("route").BeginArray();
  for (const auto& p : *poses) {
    if (p.t_us < v0.timestamp_us || p.t_us > last_us) continue;
    const Eigen::Vector3d t = (T_v0_enu * p.T_enu_sensor * T_robot_sensor.Inverse()).Translation();
    w->Number(t.x(), 5).Number(t.y(), 5);
  }
  w->EndArray();
  return Ok{};
}

// Every stride-th point so that at most max_points remain.
template <typename Point, typename Fn>
size_t WriteThinned(const std::vector<Point>& points, size_t max_points, Fn xy, JsonWriter* w) {
  const size_t stride = std::max<size_t>(1, (points.size() + max_points - 1) / max_points);
  size_t n = 0;
  w->BeginArray();
  for (size_t i = 0; i < points.size(); i += stride) {
    const auto p = xy(points[i]);
    if (!p) continue;
    w->Number(p->x(), 5).Number(p->y(), 5);
    ++n;
  }
  w->EndArray();
  return n;
}

struct LiveScanPoints {
  std::vector<Eigen::Vector3d> points;  // sensor frame at the scan's stamp
  bool deskewed = false;                // false: no recorded velocity at the stamp
};

// The live scan in the sensor frame at its stamp, as the pipeline sees it: lidar points as
// recorded, radar CFAR targets; each motion-compensated (radar also Doppler-corrected, with
// the pipeline's Doppler constant) by the drive's recorded velocity at the stamp.
Result<LiveScanPoints> LiveScan(const sensors::BoreasFolder& seq, const std::string& live,
                                int64_t t_us) {
  const sensors::Sensor s = live == "radar" ? sensors::Sensor::kRadar : sensors::Sensor::kLidar;
  const auto times = seq.FrameTimes(s);
  const auto it = std::lower_bound(times.begin(), times.end(), t_us);
  if (it == times.end() || *it != t_us)
    return Error{seq.Path().string() + ": no " + live + " scan stamped " + std::to_string(t_us)};
  const size_t index = static_cast<size_t>(it - times.begin());
  std::vector<TimedPoint> timed;
  double beta = 0.0;
  if (s == sensors::Sensor::kLidar) {
    auto scan = seq.Lidar(index);
    if (!scan.ok()) return scan.error();
    for (const auto& p : scan->points) timed.push_back({Eigen::Vector3d(p.x, p.y, p.z), p.t});
  } else {
    auto scan = seq.Radar(index);
    if (!scan.ok()) return scan.error();
    auto targets = radar::DetectRadarTargets(*scan);
    if (!targets.ok()) return Error{seq.RadarPath(index).string() + ": " + targets.error().message};
    for (const auto& p : targets->points) timed.push_back({p.position.cast<double>(), p.dt_s});
    beta = estimation::CtIcpConfig::Radar().doppler_beta;
  }
  LiveScanPoints out;
  for (const boreas::PoseRecord& rec : seq.GroundTruth(s)) {
    if (rec.t_us != t_us) continue;
    out.points = DeskewScan(timed, rec, beta);
    out.deskewed = true;
    return out;
  }
  for (const TimedPoint& p : timed) out.points.push_back(p.q_s);
  return out;
}

Status WriteScanOnSubmap(const ResultsFolder& folder, JsonWriter* w) {
  const auto pipelines = SubfolderNames(folder.root / "loc");
  if (pipelines.empty()) return Error{(folder.root / "loc").string() + ": no localization results"};
  // Radar over lidar first (the paper's Fig. 7), then whatever there is.
  std::vector<std::string> order;
  if (std::find(pipelines.begin(), pipelines.end(), "radar-to-lidar") != pipelines.end())
    order.push_back("radar-to-lidar");
  for (const auto& p : pipelines)
    if (p != "radar-to-lidar") order.push_back(p);
  std::string reasons;
  for (const auto& name : order) {
    const auto dash = name.find("-to-");
    if (dash == std::string::npos) continue;
    const std::string live = name.substr(0, dash), map_sensor = name.substr(dash + 4);
    const auto files = FilesEndingWith(folder.LocalizationDir(name), ".txt");
    if (files.empty()) continue;
    auto estimates = ReadLocalizationFile(files.front());
    if (!estimates.ok()) {
      reasons += estimates.error().message + "; ";
      continue;
    }
    auto graph = map::LoadMap(folder.MapDir(map_sensor));
    if (!graph.ok()) {
      reasons += graph.error().message + "; ";
      continue;
    }
    auto seq = sensors::BoreasFolder::Open(folder.gt_root / files.front().stem());
    if (!seq.ok()) {
      reasons += seq.error().message + "; ";
      continue;
    }
    // The middle estimate: past the start-up, representative of the run.
    const LocalizationEstimate& e = (*estimates)[estimates->size() / 2];
    const map::Vertex* vertex = nullptr;
    for (const auto& v : graph->vertices())
      if (v.timestamp_us == e.t_ref_us) vertex = &v;
    if (!vertex) {
      reasons += files.front().string() + ": t_ref " + std::to_string(e.t_ref_us) +
                 " is no vertex of " + folder.MapDir(map_sensor).string() + "; ";
      continue;
    }
    auto scan = LiveScan(**seq, live, e.t_test_us);
    if (!scan.ok()) {
      reasons += scan.error().message + "; ";
      continue;
    }
    // Submap points are in the vertex (robot) frame; the estimate maps the live sensor
    // frame s2 into the map sensor frame s1.
    const SE3 T_robot_s1 = graph->sensor() ? graph->sensor()->T_robot_sensor : SE3();
    const SE3 T_vertex_s2 = T_robot_s1 * e.T_s1_s2;
    w->Key("pipeline").String(name).Key("sequence").String(files.front().stem().string());
    w->Key("t_test_us").Int(e.t_test_us).Key("vertex").Int(vertex->id);
    w->Key("submap");
    const size_t n_map = WriteThinned(
        vertex->submap.points, kMaxSubmapPoints,
        [](const cloud::CloudPoint& p) -> std::optional<Eigen::Vector3d> {
          if (std::abs(p.position.x()) > kSubmapHalfWidthM ||
              std::abs(p.position.y()) > kSubmapHalfWidthM)
            return std::nullopt;
          return p.position.cast<double>();
        },
        w);
    w->Key("scan");
    const size_t n_scan = WriteThinned(
        scan->points, kMaxScanPoints,
        [&](const Eigen::Vector3d& p) -> std::optional<Eigen::Vector3d> {
          const Eigen::Vector3d q = T_vertex_s2 * p;
          if (!q.allFinite() || std::abs(q.x()) > kSubmapHalfWidthM ||
              std::abs(q.y()) > kSubmapHalfWidthM)
            return std::nullopt;
          return q;
        },
        w);
    w->Key("submap_points").Int(static_cast<long long>(n_map));
    w->Key("scan_points").Int(static_cast<long long>(n_scan));
    w->Key("scan_deskewed").Bool(scan->deskewed);
    return Ok{};
  }
  return Error{reasons.empty() ? "no localization file to take a live scan from" : reasons};
}

std::string MissingJson(const std::string& key, const std::string& value,
                        const std::string& reason) {
  JsonWriter w;
  w.BeginObject();
  if (!key.empty()) w.Key(key).String(value);
  w.Key("missing").String(reason).EndObject();
  return w.str();
}

}  // namespace

std::string MapSectionJson(const ResultsFolder& folder) {
  JsonWriter w;
  w.BeginObject().Key("maps").BeginArray();
  for (const std::string sensor : {"lidar", "radar"}) {
    JsonWriter one;
    one.BeginObject().Key("sensor").String(sensor);
    const Status s = WriteMap(folder, sensor, &one);
    w.Raw(s.ok() ? one.EndObject().str() : MissingJson("sensor", sensor, s.error().message));
  }
  w.EndArray().EndObject();
  return w.str();
}

std::string ScanOnSubmapJson(const ResultsFolder& folder) {
  JsonWriter w;
  w.BeginObject();
  const Status s = WriteScanOnSubmap(folder, &w);
  if (!s.ok()) return MissingJson("", "", s.error().message);
  return w.EndObject().str();
}

}  // namespace whiteout::eval::report
