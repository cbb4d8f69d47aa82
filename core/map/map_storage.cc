#include "core/map/map_storage.h"

#include <system_error>

#include "core/map/map_io.h"

namespace whiteout::map {
namespace fs = std::filesystem;

double TeachPathLengthM(const PoseGraph& graph) {
  double length_m = 0.0;
  for (const Edge& e : graph.edges()) {
    if (e.kind == EdgeKind::kTemporal && graph.vertex(e.from).run == kTeachRun) {
      length_m += e.T_to_from.Translation().norm();
    }
  }
  return length_m;
}

Result<MapStorage> MeasureMapStorage(const fs::path& map_dir) {
  Result<PoseGraph> graph = LoadMap(map_dir);
  if (!graph) return graph.error();
  MapStorage out;
  std::error_code ec;
  out.graph_bytes = fs::file_size(map_dir / kGraphFileName, ec);
  if (ec) return Error{(map_dir / kGraphFileName).string() + ": " + ec.message()};
  for (VertexId id = 0; id < graph->num_vertices(); ++id) {
    const fs::path file = map_dir / SubmapRelativePath(id);
    out.submap_bytes += fs::file_size(file, ec);
    if (ec) return Error{file.string() + ": " + ec.message()};
  }
  for (fs::recursive_directory_iterator it(map_dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec)) out.total_bytes += it->file_size(ec);
  }
  if (ec) return Error{map_dir.string() + ": cannot list its files: " + ec.message()};
  out.teach_path_length_m = TeachPathLengthM(*graph);
  if (!(out.teach_path_length_m > 0.0)) {
    return Error{map_dir.string() + ": the teach run has no path length; no per-km figure"};
  }
  out.bytes_per_km = static_cast<double>(out.total_bytes) / (out.teach_path_length_m * 1e-3);
  return out;
}

}  // namespace whiteout::map
