#include "apps/runner/config_yaml.h"

#include <fstream>

#include "core/base/atomic_file.h"

namespace whiteout::runner {

Result<ConfigDocument> ConfigDocument::Load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return Error{path.string() + ": no such config file"};
  ConfigDocument doc;
  doc.source_ = path.string();
  try {
    doc.root_ = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    return Error{path.string() + ": not valid YAML: " + e.what()};
  }
  if (doc.root_.IsNull()) doc.root_ = YAML::Node(YAML::NodeType::Map);
  if (!doc.root_.IsMap()) return Error{path.string() + ": top level must be a map of sections"};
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
