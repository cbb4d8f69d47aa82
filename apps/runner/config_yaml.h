// YAML overrides for the modules' typed configuration structs.
//
// Each module keeps a plain struct with the paper's values as defaults. A section
// binder lists its fields once:
//   template <class V> void BindFields(V& v, LidarConfig& c) { v("crop_m", c.crop_m); ... }
// and the same list drives reading (override only what the file names; unknown keys
// are errors, so a typo never silently falls back to a default) and writing (the
// effective configuration written next to every result).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace whiteout::runner {

// Reads fields of one section from a YAML map, recording problems instead of throwing.
class YamlFieldReader {
 public:
  YamlFieldReader(const YAML::Node& section, std::string where)
      : section_(section), where_(std::move(where)) {}

  template <typename T>
  void operator()(const char* key, T& field) {
    seen_.insert(key);
    const YAML::Node n = section_[key];
    if (!n) return;
    try {
      Assign(n, field);
    } catch (const YAML::Exception&) {
      errors_.push_back(where_ + "." + key + ": cannot read '" + Dump(n) + "' as " +
                        TypeName(field));
    }
  }

  // A binder found the value of `key` unacceptable (e.g. an unknown enum name).
  void Invalid(const char* key, const std::string& message) {
    errors_.push_back(where_ + "." + key + ": " + message);
  }

  // Keys present in the file that no field claimed.
  void CheckUnknownKeys() {
    if (!section_.IsMap()) return;
    for (const auto& kv : section_) {
      const std::string key = kv.first.as<std::string>();
      if (!seen_.count(key)) errors_.push_back(where_ + "." + key + ": unknown key");
    }
  }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  template <typename T>
  static void Assign(const YAML::Node& n, T& field) {
    field = n.as<T>();
  }
  template <int N>
  static void Assign(const YAML::Node& n, Eigen::Matrix<double, N, 1>& field) {
    if (!n.IsSequence() || n.size() != static_cast<size_t>(N))
      throw YAML::Exception(YAML::Mark::null_mark(), "wrong length");
    for (int i = 0; i < N; ++i) field[i] = n[i].as<double>();
  }
  static std::string Dump(const YAML::Node& n) {
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  }
  template <typename T>
  static std::string TypeName(const T&) {
    if constexpr (std::is_same_v<T, bool>) return "a boolean";
    else if constexpr (std::is_integral_v<T>) return "an integer";
    else if constexpr (std::is_floating_point_v<T>) return "a number";
    else if constexpr (std::is_same_v<T, std::string>) return "a string";
    else return "a list of " + std::to_string(T::RowsAtCompileTime) + " numbers";
  }

  YAML::Node section_;
  std::string where_;
  std::set<std::string> seen_;
  std::vector<std::string> errors_;
};

// Writes fields of one section into a YAML map.
class YamlFieldWriter {
 public:
  explicit YamlFieldWriter(YAML::Node& section) : section_(section) {}
  void Invalid(const char*, const std::string&) {}
  template <typename T>
  void operator()(const char* key, T& field) {
    if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < field.size(); ++i) list.push_back(field[i]);
      list.SetStyle(YAML::EmitterStyle::Flow);
      section_[key] = list;
    } else {
      section_[key] = field;
    }
  }

 private:
  YAML::Node& section_;
};

// A YAML document of named sections, each bound to one config struct.
class ConfigDocument {
 public:
  // Parses `path`; an Error names the file and the YAML problem.
  static Result<ConfigDocument> Load(const std::filesystem::path& path);
  ConfigDocument() : root_(YAML::NodeType::Map), source_("(defaults)") {}

  // Overrides the struct's fields from section `name` (if present) with binder `bind`.
  template <typename Config, typename Binder>
  void Read(const char* name, Config& config, Binder bind) {
    claimed_.insert(name);
    const YAML::Node section = root_[name];
    if (!section) return;
    if (!section.IsMap()) {
      errors_.push_back(source_ + ": section '" + name + "' must be a map");
      return;
    }
    YamlFieldReader reader(section, source_ + ": " + name);
    bind(reader, config);
    reader.CheckUnknownKeys();
    errors_.insert(errors_.end(), reader.errors().begin(), reader.errors().end());
  }

  // All problems found so far, plus sections nobody claimed.
  Status Finish() const;

 private:
  YAML::Node root_;
  std::string source_;
  std::set<std::string> claimed_;
  std::vector<std::string> errors_;
};

// Collects sections for the effective configuration and writes it atomically.
class EffectiveConfig {
 public:
  template <typename Config, typename Binder>
  void Add(const char* name, Config config, Binder bind) {
    YAML::Node section(YAML::NodeType::Map);
    YamlFieldWriter writer(section);
    bind(writer, config);
    root_[name] = section;
  }
  std::string ToYaml() const;
  // Writes to a temporary file beside `path`, then renames it into place.
  Status Write(const std::filesystem::path& path) const;

 private:
  YAML::Node root_{YAML::NodeType::Map};
};

}  // namespace whiteout::runner
