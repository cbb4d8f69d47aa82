// A small streaming JSON writer for the report's data block: objects, arrays, strings
// (escaped so the text is also safe inside an HTML <script> element), finite numbers
// (non-finite ones become null, which JSON cannot otherwise hold).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace whiteout::eval::report {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view key);
  JsonWriter& String(std::string_view s);
  JsonWriter& Number(double v, int significant_digits = 6);
  JsonWriter& Int(long long v);
  JsonWriter& Bool(bool v);
  JsonWriter& Null();
  // Appends already-serialized JSON (a value written by another JsonWriter).
  JsonWriter& Raw(std::string_view json);

  const std::string& str() const { return out_; }

 private:
  void BeforeValue();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

// JSON string literal with quotes; '<', '>' and '&' escaped as \u00XX.
std::string JsonQuote(std::string_view s);

}  // namespace whiteout::eval::report
