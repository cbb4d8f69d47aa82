// `--key value` and `--flag` parsing shared by the subcommands, with errors that name
// the option and what is wrong.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace whiteout::apps {

struct OptionSpec {
  std::string name;  // without the leading dashes
  bool takes_value = true;
  bool required = false;
  std::string help;
};

class CliArgs {
 public:
  // argv[0] is the subcommand name. Errors: unknown option, missing value, missing
  // required option, an option given twice, a stray positional argument.
  static Result<CliArgs> Parse(int argc, char** argv, const std::vector<OptionSpec>& specs);

  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> Get(const std::string& name) const;
  std::string GetOr(const std::string& name, const std::string& fallback) const;
  // Number parsing: an Error says "--name: 'x' is not a number".
  Result<double> GetDouble(const std::string& name, double fallback) const;
  Result<long long> GetInt(const std::string& name, long long fallback) const;
  bool help_requested() const { return help_; }

  static std::string Usage(const std::string& command, const std::vector<OptionSpec>& specs);

 private:
  std::map<std::string, std::string> values_;
  bool help_ = false;
};

}  // namespace whiteout::apps
