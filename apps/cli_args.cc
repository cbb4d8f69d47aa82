#include "apps/cli_args.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace whiteout::apps {

Result<CliArgs> CliArgs::Parse(int argc, char** argv, const std::vector<OptionSpec>& specs) {
  CliArgs args;
  const std::string command = argc > 0 ? argv[0] : "whiteout";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      args.help_ = true;
      return args;
    }
    if (a.rfind("--", 0) != 0)
      return Error{command + ": unexpected argument '" + a + "' (options start with --)"};
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name == name) spec = &s;
    if (!spec) return Error{command + ": unknown option --" + name + " (see --help)"};
    if (args.values_.count(name)) return Error{command + ": --" + name + " given twice"};
    if (spec->takes_value && !inline_value) {
      if (i + 1 >= argc) return Error{command + ": --" + name + " needs a value"};
      value = argv[++i];
    }
    args.values_[name] = spec->takes_value ? value : "1";
  }
  for (const auto& s : specs)
    if (s.required && !args.values_.count(s.name))
      return Error{command + ": --" + s.name + " is required (see --help)"};
  return args;
}

std::optional<std::string> CliArgs::Get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string CliArgs::GetOr(const std::string& name, const std::string& fallback) const {
  return Get(name).value_or(fallback);
}

Result<double> CliArgs::GetDouble(const std::string& name, double fallback) const {
  const auto v = Get(name);
  if (!v) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(d))
    return Error{"--" + name + ": '" + *v + "' is not a number"};
  return d;
}

Result<long long> CliArgs::GetInt(const std::string& name, long long fallback) const {
  const auto v = Get(name);
  if (!v) return fallback;
  long long out = 0;
  const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || ptr != v->data() + v->size())
    return Error{"--" + name + ": '" + *v + "' is not an integer"};
  return out;
}

std::string CliArgs::Usage(const std::string& command, const std::vector<OptionSpec>& specs) {
  std::string out = "usage: whiteout " + command;
  for (const auto& s : specs) {
    std::string o = "--" + s.name + (s.takes_value ? " <value>" : "");
    out += s.required ? " " + o : " [" + o + "]";
  }
  out += "\n";
  for (const auto& s : specs) out += "  --" + s.name + "  " + s.help + "\n";
  return out;
}

}  // namespace whiteout::apps
