// output/json_reader: what json_writer writes reads back to the same value (dumped again
// byte for byte), and malformed text names where it went wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "output/json_reader.hpp"

namespace dem {
namespace {

TEST(JsonReader, ReadsBackWhatTheWriterWrites) {
  JsonValue v = JsonValue::object();
  v["status"] = "finished";
  v["n_particles"] = 885;
  v["wall_time_s"] = 0.1 + 0.2;  // 17 digits, read back bit for bit
  v["tiny"] = -1.25e-300;
  v["ok"] = true;
  v["nothing"] = JsonValue();
  v["quote \"and\\ tab\t"] = "line\nbreak\x01";
  JsonValue results = JsonValue::object();
  results["dilation_gradient"]["slope"] = 0.612;
  JsonValue list = JsonValue::array();
  list.push_back(1);
  list.push_back(JsonValue::object());
  list.push_back(JsonValue::array());
  results["list"] = list;
  v["results"] = results;
  for (const int indent : {2, -1}) {
    const JsonValue back = parse_json(v.dump(indent));
    EXPECT_EQ(back.dump(), v.dump());
    EXPECT_EQ(*json_at(back, {"wall_time_s"})->number(), 0.1 + 0.2);
    EXPECT_EQ(*json_at(back, {"results", "dilation_gradient", "slope"})->number(), 0.612);
    EXPECT_EQ(*json_at(back, {"status"})->string(), "finished");
  }
}

TEST(JsonReader, MalformedTextNamesTheOffset) {
  for (const char* bad : {"{\"a\": }", "{\"a\" 1}", "[1, 2", "\"open", "{} x", "nul", "1.2.3"}) {
    try {
      parse_json(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("at byte"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace dem
