#include "apps/runner/config_yaml.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/base/atomic_file.h"

namespace whiteout::runner {

namespace {

// yaml-cpp keeps every pair of a map with a repeated key and answers lookups with the
// first, so a second `voxel_size_m:` would be ignored without a word: refuse it instead.
Status CheckDuplicateKeys(const YAML::Node& node, const std::string& source,
                          const std::string& where) {
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      // Lookups and error messages need plain names; `? [a, b]: 1` is not one.
      if (!kv.first.IsScalar()) {
        return Error{source + ":" + std::to_string(line) + ": a key under '" +
                     (where.empty() ? std::string("(top level)") : where) +
                     "' is not a plain name"};
      }
      const std::string key = kv.first.Scalar();
      const std::string path = where.empty() ? key : where + "." + key;
      auto [it, inserted] = first_line.emplace(key, line);
      if (!inserted) {
        return Error{source + ":" + std::to_string(line) + ": key '" + path +
                     "' appears twice (first on line " + std::to_string(it->second) +
                     "); remove one"};
      }
      if (Status s = CheckDuplicateKeys(kv.second, source, path); !s.ok()) return s;
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      if (Status s = CheckDuplicateKeys(node[i], source, where + "[" + std::to_string(i) + "]");
          !s.ok())
        return s;
    }
  }
  return Ok{};
}

}  // namespace

Result<ConfigDocument> ConfigDocument::Load(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return Error{path.string() + ": no such config file"};
  if (std::filesystem::is_directory(status))
    return Error{path.string() + ": is a folder, expected a YAML config file"};
  // Read the bytes ourselves: yaml-cpp's LoadFile lets a stream failure escape as
  // std::ios_base::failure, which no YAML::Exception handler catches.
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path.string() + ": cannot open config file: " + std::strerror(errno)};
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) return Error{path.string() + ": cannot read config file"};
    text = buffer.str();
  }
  ConfigDocument doc;
  doc.source_ = path.string();
  try {
    doc.root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Error{path.string() + ": not valid YAML: " + e.what()};
  } catch (const std::exception& e) {
    return Error{path.string() + ": cannot parse: " + e.what()};
  }
  if (doc.root_.IsNull()) doc.root_ = YAML::Node(YAML::NodeType::Map);
  if (!doc.root_.IsMap()) return Error{path.string() + ": top level must be a map of sections"};
  if (Status s = CheckDuplicateKeys(doc.root_, doc.source_, ""); !s.ok()) return s.error();
  return doc;
}

Status ConfigDocument::Finish() const {
  std::vector<std::string> all = errors_;
  for (const auto& kv : root_) {
    const std::string name = kv.first.as<std::string>();
    if (!claimed_.count(name)) all.push_back(source_ + ": unknown section '" + name + "'");
  }
  if (all.empty()) return Ok{};
  std::string message = all.front();
  for (size_t i = 1; i < all.size(); ++i) message += "; " + all[i];
  return Error{message};
}

std::string EffectiveConfig::ToYaml() const {
  YAML::Emitter out;
  out << root_;
  return std::string(out.c_str()) + "\n";
}

Status EffectiveConfig::Write(const std::filesystem::path& path) const {
  return whiteout::WriteFileAtomically(path, ToYaml());
}

}  // namespace whiteout::runner
