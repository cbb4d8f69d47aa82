#include "sensors/formats/cloud_file.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "core/base/atomic_file.h"

namespace whiteout::sensors {
namespace {

static_assert(std::endian::native == std::endian::little,
              "binary PLY/PCD/.bin are read as little endian in place");

Error Bad(const std::filesystem::path& path, const std::string& what) {
  return Error{"'" + path.string() + "': " + what};
}

Result<std::string> Slurp(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Bad(path, "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Bad(path, "cannot open the file");
  std::string data;
  in.seekg(0, std::ios::end);
  data.resize(static_cast<size_t>(in.tellg()));
  in.seekg(0);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in) return Bad(path, "cannot read the file");
  return data;
}

// One line of a header or a text body, without its end of line; advances `pos`.
std::string_view NextLine(std::string_view data, size_t* pos) {
  const size_t start = *pos;
  size_t end = data.find('\n', start);
  if (end == std::string_view::npos) end = data.size();
  *pos = std::min(data.size(), end + 1);
  std::string_view line = data.substr(start, end - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',')) ++i;
    const size_t s = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != ',') ++i;
    if (i > s) out.push_back(line.substr(s, i - s));
  }
  return out;
}

std::optional<double> ParseNumber(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size()) {
    // from_chars rejects "nan"/"inf" spellings some writers use; so does the strict reader.
    return std::nullopt;
  }
  return v;
}

std::optional<long long> ParseCount(std::string_view t) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || v < 0) return std::nullopt;
  return v;
}

// A scalar type of a binary record: its size and how to read it as double.
enum class Scalar { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };

int SizeOf(Scalar s) {
  switch (s) {
    case Scalar::kI8: case Scalar::kU8: return 1;
    case Scalar::kI16: case Scalar::kU16: return 2;
    case Scalar::kI32: case Scalar::kU32: case Scalar::kF32: return 4;
    case Scalar::kI64: case Scalar::kU64: case Scalar::kF64: return 8;
  }
  return 0;
}

double Load(const char* p, Scalar s) {
  auto get = [p]<typename T>(T) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return static_cast<double>(v);
  };
  switch (s) {
    case Scalar::kI8: return get(int8_t{});
    case Scalar::kU8: return get(uint8_t{});
    case Scalar::kI16: return get(int16_t{});
    case Scalar::kU16: return get(uint16_t{});
    case Scalar::kI32: return get(int32_t{});
    case Scalar::kU32: return get(uint32_t{});
    case Scalar::kI64: return get(int64_t{});
    case Scalar::kU64: return get(uint64_t{});
    case Scalar::kF32: return get(float{});
    case Scalar::kF64: return get(double{});
  }
  return 0.0;
}

std::optional<Scalar> PlyScalar(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::kI8;
  if (t == "uchar" || t == "uint8") return Scalar::kU8;
  if (t == "short" || t == "int16") return Scalar::kI16;
  if (t == "ushort" || t == "uint16") return Scalar::kU16;
  if (t == "int" || t == "int32") return Scalar::kI32;
  if (t == "uint" || t == "uint32") return Scalar::kU32;
  if (t == "float" || t == "float32") return Scalar::kF32;
  if (t == "double" || t == "float64") return Scalar::kF64;
  return std::nullopt;
}

// Where x y z and the normal sit in one record (field index, byte offset, type).
struct Field {
  int index = -1;
  size_t offset = 0;
  Scalar type = Scalar::kF32;
};
struct Layout {
  Field xyz[3], normal[3];
  size_t record_bytes = 0;
  int num_fields = 0;
  bool has_normals() const { return normal[0].index >= 0; }
};

// Names the coordinate fields of `layout` from (name, type) pairs; x y z must be floats.
Status AssignField(const std::filesystem::path& path, std::string_view name, Scalar type,
                   int index, size_t offset, const char* normal_prefix, Layout* l) {
  static constexpr std::string_view kXyz[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const bool is_xyz = name == kXyz[k];
    const bool is_normal = name == std::string(normal_prefix) + std::string(kXyz[k]);
    if (!is_xyz && !is_normal) continue;
    if (type != Scalar::kF32 && type != Scalar::kF64)
      return Bad(path, "property '" + std::string(name) + "' must be float or double");
    (is_xyz ? l->xyz[k] : l->normal[k]) = {index, offset, type};
  }
  return Ok{};
}

Status CheckLayout(const std::filesystem::path& path, const Layout& l, const char* nx_name) {
  for (int k = 0; k < 3; ++k)
    if (l.xyz[k].index < 0) return Bad(path, "the points have no x, y and z");
  const int normals = (l.normal[0].index >= 0) + (l.normal[1].index >= 0) + (l.normal[2].index >= 0);
  if (normals != 0 && normals != 3)
    return Bad(path, std::string("only some of the normal fields (") + nx_name + "...) are present");
  return Ok{};
}

Status Store(const std::filesystem::path& path, const char* what, size_t i, const double v[6],
             bool normals, bool drop_nan, CloudFile* out) {
  const Eigen::Vector3d p(v[0], v[1], v[2]);
  if (!p.allFinite()) {
    if (drop_nan && (std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]))) return Ok{};
    return Bad(path, std::string(what) + " " + std::to_string(i) + " has a non-finite coordinate");
  }
  out->points.push_back(p);
  if (normals) out->normals.emplace_back(v[3], v[4], v[5]);
  return Ok{};
}

Status ReadBinaryRecords(const std::filesystem::path& path, std::string_view body, size_t count,
                         const Layout& l, const char* what, bool drop_nan, CloudFile* out) {
  if (body.size() / l.record_bytes < count)
    return Bad(path, "cut short: " + std::to_string(count) + " " + what + "s of " +
                         std::to_string(l.record_bytes) + " bytes need " +
                         std::to_string(count * l.record_bytes) + " bytes after the header, found " +
                         std::to_string(body.size()));
  out->points.reserve(count);
  if (l.has_normals()) out->normals.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const char* rec = body.data() + i * l.record_bytes;
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 3; ++k) v[k] = Load(rec + l.xyz[k].offset, l.xyz[k].type);
    if (l.has_normals())
      for (int k = 0; k < 3; ++k) v[3 + k] = Load(rec + l.normal[k].offset, l.normal[k].type);
    // The common case inline; Store says what is wrong with a non-finite point.
    if (std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) {
      out->points.emplace_back(v[0], v[1], v[2]);
      if (l.has_normals()) out->normals.emplace_back(v[3], v[4], v[5]);
    } else if (auto s = Store(path, what, i, v, l.has_normals(), drop_nan, out); !s.ok()) {
      return s;
    }
  }
  return Ok{};
}

// One record per line, fields by index.
Status ReadAsciiRecords(const std::filesystem::path& path, std::string_view data, size_t pos,
                        size_t count, const Layout& l, const char* what, bool drop_nan,
                        int first_line, CloudFile* out) {
  out->points.reserve(count);
  int line_no = first_line;
  for (size_t i = 0; i < count; ++line_no) {
    if (pos >= data.size())
      return Bad(path, "cut short: the header announces " + std::to_string(count) + " " + what +
                           "s, the file holds " + std::to_string(i));
    const auto tokens = Tokens(NextLine(data, &pos));
    if (tokens.empty()) continue;
    if (static_cast<int>(tokens.size()) < l.num_fields)
      return Bad(path, "line " + std::to_string(line_no) + ": expected " +
                           std::to_string(l.num_fields) + " values, found " +
                           std::to_string(tokens.size()));
    double v[6] = {0, 0, 0, 0, 0, 0};
    const Field* fields[6] = {&l.xyz[0], &l.xyz[1], &l.xyz[2], &l.normal[0], &l.normal[1], &l.normal[2]};
    for (int k = 0; k < (l.has_normals() ? 6 : 3); ++k) {
      const std::string_view t = tokens[static_cast<size_t>(fields[k]->index)];
      std::optional<double> x = ParseNumber(t);
      if (!x && drop_nan && (t == "nan" || t == "NaN" || t == "-nan")) x = std::nan("");
      if (!x)
        return Bad(path, "line " + std::to_string(line_no) + ": '" + std::string(t) +
                             "' is not a number");
      v[k] = *x;
    }
    if (auto s = Store(path, what, i, v, l.has_normals(), drop_nan, out); !s.ok()) return s;
    ++i;
  }
  return Ok{};
}

Result<CloudFile> ReadPly(const std::filesystem::path& path, std::string_view data) {
  size_t pos = 0;
  if (NextLine(data, &pos) != "ply") return Bad(path, "not a PLY file (no 'ply' first line)");
  enum class Encoding { kNone, kAscii, kBinaryLe } encoding = Encoding::kNone;
  Layout l;
  long long vertex_count = -1;
  bool in_vertex = false, vertex_seen = false, header_done = false;
  int line_no = 1;
  while (pos < data.size()) {
    ++line_no;
    const auto t = Tokens(NextLine(data, &pos));
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      header_done = true;
      break;
    }
    if (t[0] == "format") {
      if (t.size() < 2) return Bad(path, "header line " + std::to_string(line_no) + ": bad format line");
      if (t[1] == "ascii") encoding = Encoding::kAscii;
      else if (t[1] == "binary_little_endian") encoding = Encoding::kBinaryLe;
      else return Bad(path, "PLY encoding '" + std::string(t[1]) + "' is not supported (ascii, binary_little_endian)");
    } else if (t[0] == "element") {
      if (t.size() != 3) return Bad(path, "header line " + std::to_string(line_no) + ": bad element line");
      if (in_vertex) in_vertex = false;
      if (t[1] == "vertex") {
        const auto n = ParseCount(t[2]);
        if (!n) return Bad(path, "header line " + std::to_string(line_no) + ": bad vertex count");
        vertex_count = *n;
        in_vertex = vertex_seen = true;
      } else if (!vertex_seen) {
        return Bad(path, "element '" + std::string(t[1]) + "' comes before the vertices (not supported)");
      }
    } else if (t[0] == "property") {
      if (!in_vertex) continue;  // properties of faces and later elements: never read
      if (t.size() >= 2 && t[1] == "list")
        return Bad(path, "vertex list properties are not supported");
      if (t.size() != 3) return Bad(path, "header line " + std::to_string(line_no) + ": bad property line");
      const auto type = PlyScalar(t[1]);
      if (!type) return Bad(path, "unknown PLY property type '" + std::string(t[1]) + "'");
      if (auto s = AssignField(path, t[2], *type, l.num_fields, l.record_bytes, "n", &l); !s.ok())
        return s.error();
      ++l.num_fields;
      l.record_bytes += static_cast<size_t>(SizeOf(*type));
    } else {
      return Bad(path, "header line " + std::to_string(line_no) + ": unknown keyword '" + std::string(t[0]) + "'");
    }
  }
  if (!header_done) return Bad(path, "the PLY header has no end_header");
  if (encoding == Encoding::kNone) return Bad(path, "the PLY header has no format line");
  if (vertex_count < 0) return Bad(path, "the PLY file has no vertex element");
  if (auto s = CheckLayout(path, l, "nx"); !s.ok()) return s.error();
  CloudFile out;
  const size_t n = static_cast<size_t>(vertex_count);
  Status s = encoding == Encoding::kAscii
                 ? ReadAsciiRecords(path, data, pos, n, l, "vertex", false, line_no + 1, &out)
                 : ReadBinaryRecords(path, data.substr(pos), n, l, "vertex", false, &out);
  if (!s.ok()) return s.error();
  return out;
}

Result<CloudFile> ReadPcd(const std::filesystem::path& path, std::string_view data) {
  size_t pos = 0;
  std::vector<std::string_view> fields, sizes, types, counts;
  long long points = -1, width = -1, height = 1;
  std::string_view encoding;
  int line_no = 0;
  while (pos < data.size() && encoding.empty()) {
    ++line_no;
    const auto t = Tokens(NextLine(data, &pos));
    if (t.empty() || t[0].front() == '#') continue;
    const std::vector<std::string_view> rest(t.begin() + 1, t.end());
    if (t[0] == "VERSION" || t[0] == "VIEWPOINT") continue;
    if (t[0] == "FIELDS") fields = rest;
    else if (t[0] == "SIZE") sizes = rest;
    else if (t[0] == "TYPE") types = rest;
    else if (t[0] == "COUNT") counts = rest;
    else if (t[0] == "WIDTH" || t[0] == "HEIGHT" || t[0] == "POINTS") {
      const auto n = rest.size() == 1 ? ParseCount(rest[0]) : std::nullopt;
      if (!n) return Bad(path, "header line " + std::to_string(line_no) + ": bad " + std::string(t[0]));
      (t[0] == "WIDTH" ? width : t[0] == "HEIGHT" ? height : points) = *n;
    } else if (t[0] == "DATA") {
      if (rest.size() != 1) return Bad(path, "header line " + std::to_string(line_no) + ": bad DATA line");
      encoding = rest[0];
    } else {
      return Bad(path, line_no == 1 ? "not a PCD file" : "header line " + std::to_string(line_no) +
                                                            ": unknown keyword '" + std::string(t[0]) + "'");
    }
  }
  if (encoding.empty()) return Bad(path, "not a PCD file (no DATA line)");
  if (encoding != "ascii" && encoding != "binary")
    return Bad(path, "PCD DATA '" + std::string(encoding) + "' is not supported (ascii, binary)");
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size()))
    return Bad(path, "FIELDS, SIZE, TYPE and COUNT do not list the same number of fields");
  if (points < 0) points = width * height;
  if (points < 0) return Bad(path, "the PCD header gives neither POINTS nor WIDTH");
  Layout l;
  for (size_t f = 0; f < fields.size(); ++f) {
    const auto size = ParseCount(sizes[f]);
    const auto count = counts.empty() ? std::optional<long long>(1) : ParseCount(counts[f]);
    if (!size || !count || *count < 1) return Bad(path, "bad SIZE or COUNT of field '" + std::string(fields[f]) + "'");
    std::optional<Scalar> type;
    const char tc = types[f].size() == 1 ? types[f][0] : '?';
    if (tc == 'F' && *size == 4) type = Scalar::kF32;
    else if (tc == 'F' && *size == 8) type = Scalar::kF64;
    else if (tc == 'I' && *size == 1) type = Scalar::kI8;
    else if (tc == 'I' && *size == 2) type = Scalar::kI16;
    else if (tc == 'I' && *size == 4) type = Scalar::kI32;
    else if (tc == 'U' && *size == 1) type = Scalar::kU8;
    else if (tc == 'U' && *size == 2) type = Scalar::kU16;
    else if (tc == 'U' && *size == 4) type = Scalar::kU32;
    else if (tc == 'I' && *size == 8) type = Scalar::kI64;
    else if (tc == 'U' && *size == 8) type = Scalar::kU64;
    if (!type) return Bad(path, "field '" + std::string(fields[f]) + "' has an unsupported TYPE/SIZE");
    if (*count == 1) {
      if (auto s = AssignField(path, fields[f], *type, l.num_fields, l.record_bytes, "normal_", &l); !s.ok())
        return s.error();
    }
    l.num_fields += static_cast<int>(*count);
    l.record_bytes += static_cast<size_t>(*size * *count);
  }
  if (auto s = CheckLayout(path, l, "normal_x"); !s.ok()) return s.error();
  CloudFile out;
  const size_t n = static_cast<size_t>(points);
  Status s = encoding == "ascii"
                 ? ReadAsciiRecords(path, data, pos, n, l, "point", true, line_no + 1, &out)
                 : ReadBinaryRecords(path, data.substr(pos), n, l, "point", true, &out);
  if (!s.ok()) return s.error();
  return out;
}

Result<CloudFile> ReadXyz(const std::filesystem::path& path, std::string_view data) {
  CloudFile out;
  size_t pos = 0;
  int line_no = 0;
  size_t columns = 0;
  while (pos < data.size()) {
    ++line_no;
    const auto t = Tokens(NextLine(data, &pos));
    if (t.empty() || t[0].front() == '#') continue;
    if (columns == 0) {
      if (t.size() != 3 && t.size() != 6)
        return Bad(path, "line " + std::to_string(line_no) + ": expected x y z or x y z nx ny nz, found " +
                             std::to_string(t.size()) + " values");
      columns = t.size();
    } else if (t.size() != columns) {
      return Bad(path, "line " + std::to_string(line_no) + ": " + std::to_string(t.size()) +
                           " values where earlier lines have " + std::to_string(columns));
    }
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (size_t k = 0; k < columns; ++k) {
      const auto x = ParseNumber(t[k]);
      if (!x) return Bad(path, "line " + std::to_string(line_no) + ": '" + std::string(t[k]) + "' is not a number");
      v[k] = *x;
    }
    if (!Eigen::Vector3d(v[0], v[1], v[2]).allFinite())
      return Bad(path, "line " + std::to_string(line_no) + " has a non-finite coordinate");
    out.points.emplace_back(v[0], v[1], v[2]);
    if (columns == 6) out.normals.emplace_back(v[3], v[4], v[5]);
  }
  return out;
}

// KITTI records are 4 float32 (x y z i), Boreas records 6 (x y z i laser_id t). A size that
// only one divides decides; when both do, the Boreas reading is taken if every record's
// laser_id is a small whole number and its t within a second of the stamp, which a KITTI
// file read 6 floats at a time essentially never gives.
Result<CloudFile> ReadFloatBin(const std::filesystem::path& path, std::string_view data) {
  if (data.empty()) return Bad(path, "the file is empty");
  const bool kitti = data.size() % 16 == 0, boreas = data.size() % 24 == 0;
  if (!kitti && !boreas)
    return Bad(path, std::to_string(data.size()) + " bytes is not a whole number of 16-byte "
                     "(KITTI x y z i) or 24-byte (Boreas x y z i laser_id t) float32 records");
  auto floats_at = [&](size_t i) {
    float f;
    std::memcpy(&f, data.data() + 4 * i, 4);
    return f;
  };
  size_t stride = 4;
  if (boreas) {
    bool looks_boreas = true;
    for (size_t r = 0; r < data.size() / 24 && looks_boreas; ++r) {
      const float id = floats_at(6 * r + 4), t = floats_at(6 * r + 5);
      looks_boreas = id >= 0.0f && id < 1024.0f && id == std::floor(id) && std::abs(t) <= 1.0f;
    }
    if (looks_boreas || !kitti) stride = 6;
  }
  CloudFile out;
  const size_t n = data.size() / (4 * stride);
  out.points.reserve(n);
  for (size_t r = 0; r < n; ++r) {
    const Eigen::Vector3d p(floats_at(stride * r), floats_at(stride * r + 1), floats_at(stride * r + 2));
    if (!p.allFinite()) return Bad(path, "point " + std::to_string(r) + " has a non-finite coordinate");
    out.points.push_back(p);
  }
  return out;
}

}  // namespace

Result<CloudFile> ReadCloudFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".pcd" && ext != ".xyz" && ext != ".bin")
    return Bad(path, "unknown cloud format '" + ext + "' (known: .ply, .pcd, .xyz, .bin)");
  auto data = Slurp(path);
  if (!data.ok()) return data.error();
  Result<CloudFile> cloud = ext == ".ply"   ? ReadPly(path, *data)
                            : ext == ".pcd" ? ReadPcd(path, *data)
                            : ext == ".xyz" ? ReadXyz(path, *data)
                                            : ReadFloatBin(path, *data);
  if (cloud.ok() && cloud->points.empty()) return Bad(path, "the cloud has no points");
  return cloud;
}

Status WriteCloudPly(const std::filesystem::path& path, const CloudFile& cloud) {
  const bool normals = !cloud.normals.empty();
  if (normals && cloud.normals.size() != cloud.points.size())
    return Bad(path, "normals and points differ in number");
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\nelement vertex " << cloud.points.size()
         << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) header << "property float nx\nproperty float ny\nproperty float nz\n";
  header << "end_header\n";
  std::string out = header.str();
  const size_t per = normals ? 6 : 3;
  std::vector<float> body(cloud.points.size() * per);
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) body[per * i + k] = static_cast<float>(cloud.points[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) body[per * i + 3 + k] = static_cast<float>(cloud.normals[i][k]);
  }
  out.append(reinterpret_cast<const char*>(body.data()), body.size() * sizeof(float));
  return WriteFileAtomically(path, out);
}

}  // namespace whiteout::sensors
