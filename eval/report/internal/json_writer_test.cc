#include "eval/report/internal/json_writer.h"

#include <doctest/doctest.h>

#include <limits>

namespace whiteout::eval::report {

TEST_CASE("JsonWriter nests objects and arrays with commas in the right places") {
  JsonWriter w;
  w.BeginObject().Key("a").Int(1).Key("b").BeginArray().Number(0.5).Number(2).EndArray();
  w.Key("c").BeginObject().EndObject().Key("d").Bool(false).EndObject();
  CHECK(w.str() == R"({"a":1,"b":[0.5,2],"c":{},"d":false})");
}

TEST_CASE("JsonWriter writes non-finite numbers as null and escapes script-closing text") {
  JsonWriter w;
  w.BeginArray().Number(std::numeric_limits<double>::quiet_NaN()).String("</script>\n\"").EndArray();
  CHECK(w.str() == R"([null,"\u003c/script\u003e\n\""])");
}

}  // namespace whiteout::eval::report
